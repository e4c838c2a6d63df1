"""The run log's bytes: ``write_log`` writes what ``np.savetxt`` with ``%.9g`` writes."""

import io

import numpy as np

from harness.runlog import FLOAT_FORMAT, LOG_NAME, read_log, write_log


def test_log_bytes_are_savetxts_with_nine_significant_digits(tmp_path):
    rng = np.random.default_rng(3)
    table = rng.normal(size=(50, 7)) * 10.0 ** rng.integers(-12, 12, size=(50, 7))
    table[3, 2], table[4, 1], table[5, 0], table[6, 6] = np.nan, -0.0, np.inf, 1e300
    columns = tuple(f"c{i}_deg" for i in range(7))
    write_log(tmp_path, columns, table)
    expected = io.StringIO()
    np.savetxt(expected, table, fmt=FLOAT_FORMAT, delimiter=",", header=",".join(columns), comments="")
    assert (tmp_path / LOG_NAME).read_text(encoding="utf-8") == expected.getvalue()
    read_columns, read_table = read_log(tmp_path)
    assert read_columns == columns and read_table.shape == table.shape
