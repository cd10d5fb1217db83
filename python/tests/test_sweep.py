"""Sweeps from Python: on local cores they are the command line's rows; on a Dask cluster of two
worker processes, shards gathered in order, the same rows bit for bit."""

import io
import os
import subprocess

import numpy as np

import twistcar

BIN = os.environ["TWISTCAR_BIN"]

AXES = {"mp": [0.1, 0.25, 0.4], "vx0": "0.5:1:3"}
FLAGS = ["sweep", "--model", "sleigh-oscillator", "--source", "series", "--order", "3", "--input", "angle",
         "--axis", "mp=0.1,0.25,0.4", "--axis", "vx0=0.5:1:3", "--eps", "0.1,0.2", "--t", "0:10:11"]


def cli_table():
    text = subprocess.run([BIN, *FLAGS], capture_output=True, text=True, check=True).stdout
    header, _, body = text.partition("\n")
    return header.split(","), np.loadtxt(io.StringIO(body), delimiter=",")


def test_a_local_sweep_is_the_command_lines():
    columns, rows = cli_table()
    frame = twistcar.sweep("sleigh-oscillator", AXES, eps=[0.1, 0.2], t="0:10:11", order=3)
    assert list(frame.columns) == columns == ["ib", "mp", "b", "r", "vx0", "eps", "t", "vx", "vy", "theta", "psi"]
    assert frame.shape == rows.shape == (3 * 3 * 2 * 11, 11)
    assert np.array_equal(frame.to_numpy(), rows)
    table = twistcar.sweep("sleigh-oscillator", AXES, eps=[0.1, 0.2], t="0:10:11", order=3, as_frame=False)
    assert np.array_equal(table["psi"], rows[:, -1])


def test_a_local_sweep_written_as_parquet_reads_back_as_the_frame(tmp_path):
    import pandas

    frame = twistcar.sweep("sleigh-oscillator", AXES, eps=[0.1, 0.2], t="0:10:11", order=3)
    path = str(tmp_path / "sweep.parquet")
    assert twistcar.sweep("sleigh-oscillator", AXES, eps=[0.1, 0.2], t="0:10:11", order=3, parquet=path) == path
    back = pandas.read_parquet(path)
    assert back.equals(frame) and back.shape == (3 * 3 * 2 * 11, 11)


def test_a_dask_sweep_on_two_worker_processes_is_the_local_one(tmp_path):
    from dask.distributed import Client, LocalCluster

    local = twistcar.sweep("sleigh-oscillator", AXES, eps=[0.1, 0.2], t="0:10:11", order=3, as_frame=False)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        seen = []
        remote = twistcar.sweep("sleigh-oscillator", AXES, eps=[0.1, 0.2], t="0:10:11", order=3, client=client,
                                shards=5, progress=lambda done, total: seen.append((done, total)), as_frame=False)
        workers = client.run(os.getpid)
        # Written as Parquet where each shard ran: a dataset directory that reads back whole.
        parts = twistcar.sweep("sleigh-oscillator", AXES, eps=[0.1, 0.2], t="0:10:11", order=3, client=client,
                               shards=3, parquet=str(tmp_path / "parts"))
    assert sorted(os.listdir(parts)) == [f"part-{k:05d}.parquet" for k in (1, 2, 3)]
    import pandas

    back = pandas.read_parquet(parts)
    assert list(back.columns) == list(local)
    for column in local:
        assert np.array_equal(back[column].to_numpy(), local[column]), column
    assert len(set(workers.values())) == 2 and os.getpid() not in workers.values(), "two other processes"
    assert seen[-1] == (5, 5) and len(seen) == 5
    assert list(remote) == list(local)
    for column in local:
        assert np.array_equal(remote[column], local[column]), column
    # Simulations too (their shards run the model file's own integration on the workers).
    sims = dict(source="simulation", eps=[0.1], t="0:2:3", as_frame=False)
    one = twistcar.sweep("sleigh-oscillator", {"mp": [0.1, 0.3]}, **sims)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        many = twistcar.sweep("sleigh-oscillator", {"mp": [0.1, 0.3]}, client=client, **sims)
    for column in one:
        assert np.array_equal(many[column], one[column]), column
