# fuzz.mk -- placeholder, filled in below
