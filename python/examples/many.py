"""Many trials: analyze_many serially and on a Dask LocalCluster of two worker processes,
with the wall time of each and whether the results are equal.

    python python/examples/many.py [--uncertainty N] [PATH ...]

Defaults to the repository's examples/ (five SYNTHETIC presses, each with its subject file
beside it). ``--uncertainty N`` repeats each analysis N times for its bands, a load
worth spreading over workers. On a real cluster, replace the LocalCluster by
``Client("tcp://scheduler:8786")``.
"""

import argparse
import pathlib
import time

from dask.distributed import Client, LocalCluster

import handstand

REPO = pathlib.Path(__file__).resolve().parents[2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--uncertainty", type=int, default=None)
    parser.add_argument("paths", nargs="*", default=[str(REPO / "examples")])
    args = parser.parse_args()
    paths, options = args.paths, {"uncertainty": args.uncertainty}

    start = time.perf_counter()
    serial = handstand.analyze_many(paths, **options)
    serial_s = time.perf_counter() - start

    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None) as cluster, Client(cluster) as client:
        start = time.perf_counter()
        on_cluster = handstand.analyze_many(paths, client=client, **options)
        cluster_s = time.perf_counter() - start

    equal = on_cluster.trials_csv == serial.trials_csv and all(
        on_cluster.analyses[n].timeseries_csv == a.timeseries_csv for n, a in serial.analyses.items()
    )
    print(f"{len(serial.analyses)} trials: serial {serial_s:.3f} s, LocalCluster(2 processes) {cluster_s:.3f} s; equal: {equal}")


# Dask starts its worker processes by importing this file again: only the parent runs main.
if __name__ == "__main__":
    main()
