"""A sweep through Dask against the same sweep on one machine (issue 36 item 4): the overhead of
cutting a grid into shards run as tasks on a two-worker LocalCluster, in the same run.

    python3 benches/python_dask_sweep.py        # after `pip install .`, with dask[distributed]
"""
import time, numpy as np, twistcar
from dask.distributed import Client, LocalCluster
def main():
    axes = {"mp": np.linspace(0.1, 0.5, 40), "vx0": [0.5, 1.0]}
    kw = dict(eps=[0.05, 0.1, 0.2], t="0:20:201", order=4, as_frame=False)
    t0 = time.perf_counter(); local = twistcar.sweep("sleigh-oscillator", axes, **kw); t_local = time.perf_counter() - t0
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, Client(c) as client:
        client.run(lambda: __import__("twistcar"))
        t0 = time.perf_counter(); remote = twistcar.sweep("sleigh-oscillator", axes, client=client, **kw); t_dask = time.perf_counter() - t0
    rows = len(local["t"])
    assert all(np.array_equal(local[k], remote[k]) for k in local)
    print(f"{rows} rows: local {t_local:.2f} s ({rows/t_local:.0f} rows/s), Dask 2 workers x 1 thread, 8 shards {t_dask:.2f} s ({rows/t_dask:.0f} rows/s), ratio {t_dask/t_local:.2f}")
    
if __name__ == "__main__":
    main()