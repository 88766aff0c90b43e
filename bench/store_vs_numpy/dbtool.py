"""Small sqlite3 helpers for store_vs_numpy.sh.

    python3 dbtool.py size DB               checkpoint the WAL into the file, print its size
    python3 dbtool.py fit-rms DB SESSION    the after RMS (fit set) of the session's latest fit
    python3 dbtool.py same-steps DB1 S1 DB2 S2
        exit 1 unless the two sessions' steps hold the same values (ids and times aside); a
        session imported into schema v6 or later keeps its readings in reading_blocks, decoded
        here from the layout db/src/reading_blocks.h documents, as the two steps each stands for
"""
import os
import sqlite3
import struct
import sys

STEP_VALUES = (
    "SELECT phase, idx, label, reading_set, cmd_phi_deg, cmd_gamma_deg, cmd_theta_deg,"
    " meas_phi_deg, meas_gamma_deg, meas_theta_deg, mean_x_nt, mean_y_nt, mean_z_nt,"
    " std_x_nt, std_y_nt, std_z_nt, total_nt, started, finished, status, unstable"
    " FROM steps WHERE session_id = ? ORDER BY idx, phase")
SESSION_VALUES = "SELECT source, status, source_sha256, tool_version FROM sessions WHERE id = ?"
BLOCKS = ("SELECT first_idx, reference, labels, sets, fields FROM reading_blocks"
          " WHERE session_id = ? ORDER BY first_idx")
SET_NAMES = {"f": "fit", "t": "test"}


def block_steps(db, session):
    """The steps of a session's reading blocks, as STEP_VALUES gives a session's step rows."""
    if not db.execute("SELECT 1 FROM sqlite_schema WHERE name = 'reading_blocks'").fetchone():
        return []
    rows = []
    for first, reference, labels, sets, fields in db.execute(BLOCKS, (session,)):
        stride = 9 if reference == "vector" else 7
        values = list(struct.iter_unpack(f"<{stride}d", fields))
        for k, (label, set_char, v) in enumerate(zip(labels.split("\n"), sets, values)):
            common = (first + k, label, SET_NAMES[set_char], v[0], v[1], v[2], None, None, None)
            tail = (None, None, None)  # no sample spread
            if stride == 9:
                ref = (*v[3:6], *tail, None)
            else:
                ref = (None, None, None, *tail, v[3])
            after = (None, None, "completed", 0)
            rows.append(("reference", *common, *ref, *after))
            rows.append(("carrier", *common, *v[stride - 3:], *tail, None, *after))
    rows.sort(key=lambda row: (row[1], row[0]))  # ORDER BY idx, phase
    return rows


def steps(db, session):
    return db.execute(STEP_VALUES, (session,)).fetchall() + block_steps(db, session)


def main():
    what = sys.argv[1]
    if what == "size":
        db = sqlite3.connect(sys.argv[2])
        db.execute("PRAGMA wal_checkpoint(TRUNCATE)").fetchall()
        db.close()
        print(os.path.getsize(sys.argv[2]))
    elif what == "fit-rms":
        db = sqlite3.connect(sys.argv[2])
        row = db.execute("SELECT after_rms_nt FROM fits WHERE session_id = ? ORDER BY id DESC"
                         " LIMIT 1", (int(sys.argv[3]),)).fetchone()
        print(f"{row[0]:.4f}" if row and row[0] is not None else "none")
    elif what == "same-steps":
        a = sqlite3.connect(sys.argv[2])
        b = sqlite3.connect(sys.argv[4])
        sa, sb = int(sys.argv[3]), int(sys.argv[5])
        same = (a.execute(SESSION_VALUES, (sa,)).fetchall()
                == b.execute(SESSION_VALUES, (sb,)).fetchall()
                and steps(a, sa) == steps(b, sb))
        sys.exit(0 if same else 1)
    else:
        sys.exit(f"dbtool.py: unknown command {what}")


if __name__ == "__main__":
    main()
