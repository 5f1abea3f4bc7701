"""The sweep engine: run specs (plain data) mapped to results in this process, on a local
pool of processes or on a Dask cluster (`engine.py`), and sweeps of scenario runs written
as resumable CSV rows (`rows.py`, `sweep.py`)."""
