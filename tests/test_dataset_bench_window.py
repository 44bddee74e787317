"""``bench --dataset``'s steady state: images/s over the window where every worker is warm and
busy is the workers' own rate, whatever their start-up and however the last shards fall."""

from __future__ import annotations

import heapq

import pytest

from seamirror.bench.dataset import steady_window


def _stamps(workers: int, count: int, shard: int, sample_s: float, starts: list[float]):
    """When each sample finishes: shards taken in order by whichever worker is free first."""
    shards = [min(shard, count - i) for i in range(0, count, shard)]
    free = [(starts[w], w) for w in range(workers)]
    heapq.heapify(free)
    out = []
    for size in shards:
        t, w = heapq.heappop(free)
        for _ in range(size):
            t += sample_s
            out.append((t, w))
        heapq.heappush(free, (t, w))
    return sorted(out)


@pytest.mark.parametrize(
    ("workers", "count", "starts"),
    [(1, 48, [4.0]), (2, 48, [4.0, 5.1]), (2, 44, [3.0, 3.2]), (3, 50, [2.0, 2.5, 6.0])],
)
def test_the_steady_window_gives_the_workers_rate(workers, count, starts):
    shard, sample_s = 4, 0.5
    log = _stamps(workers, count, shard, sample_s, starts)
    stamps = [t for t, _ in log]
    first, last = steady_window(log, workers, shard)
    rate = (last - first) / (stamps[last] - stamps[first])
    assert rate == pytest.approx(workers / sample_s, rel=1e-9)
    # the whole run from the first stamp to the last would not: start-up and tail lower it
    if workers > 1:
        assert (count - 1) / (stamps[-1] - stamps[0]) < 0.97 * workers / sample_s
