"""The replay pass rendered by several processes writes the same dataset as one process does."""

import pyarrow.parquet as pq


def _record(run_in_libero_venv, root, workers: int):
    # Task 70's scripted episodes are among the shortest (about 106 steps; 10 of 10 from init states 0-9).
    proc = run_in_libero_venv(["-m", "idagc_bench.libero", "record", "--tasks", "libero_90:70", "--episodes", "2",
                               "--first-init-state", "0", "--root", str(root), "--image-size", "32", "--no-video",
                               "--render-workers", str(workers)], timeout=600)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-4000:]
    files = sorted((root / "data").rglob("*.parquet"))
    assert files, f"no parquet under {root / 'data'}"
    return [pq.read_table(f).to_pylist() for f in files]


def test_two_render_workers_write_the_frames_one_writes(tmp_path, run_in_libero_venv):
    one = _record(run_in_libero_venv, tmp_path / "one", 1)
    two = _record(run_in_libero_venv, tmp_path / "two", 2)
    rows = [row for table in one for row in table]
    assert {row["episode_index"] for row in rows} == {0, 1}
    image = rows[0]["observation.images.image"]
    assert image["bytes"], "the frames should be stored in the parquet file"
    assert one == two
