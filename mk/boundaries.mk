# boundaries.mk -- the module boundary check (filled in by the next commit).
