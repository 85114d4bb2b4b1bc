"""latency_hist.py -- what the real-time benches (bench.sh, bench_app.sh) share: a latency
histogram's quantile and cyclictest's histogram output (-h) read into one."""


def quantile(hist, q):
    """The bin (us) holding quantile q of a {bin: count} histogram; None when empty."""
    n = sum(hist.values())
    want, seen = int(q * (n - 1)) + 1, 0
    for b in sorted(hist):
        seen += hist[b]
        if seen >= want:
            return b
    return None


def cyclictest(path):
    """cyclictest -h 1000 -q output: ({bin_us: count}, max_us); overflows go to bin 1000."""
    hist, mx, over = {}, None, 0
    for line in open(path):
        if line.startswith("# Max Latencies:"):
            mx = int(line.split(":")[1].split()[0])
        elif line.startswith("# Histogram Overflows:"):
            over = int(line.split(":")[1].split()[0])
        elif line[:1].isdigit():
            b, c = line.split()[:2]
            if int(c):
                hist[int(b)] = int(c)
    if over:
        hist[1000] = hist.get(1000, 0) + over
    return hist, mx
