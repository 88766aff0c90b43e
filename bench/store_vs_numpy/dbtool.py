"""Small sqlite3 helpers for store_vs_numpy.sh.

    python3 dbtool.py size DB               checkpoint the WAL into the file, print its size
    python3 dbtool.py fit-rms DB SESSION    the after RMS (fit set) of the session's latest fit
    python3 dbtool.py same-steps DB1 S1 DB2 S2
        exit 1 unless the two sessions' steps hold the same values (ids and times aside)
"""
import os
import sqlite3
import sys

STEP_VALUES = (
    "SELECT phase, idx, label, reading_set, cmd_phi_deg, cmd_gamma_deg, cmd_theta_deg,"
    " meas_phi_deg, meas_gamma_deg, meas_theta_deg, mean_x_nt, mean_y_nt, mean_z_nt,"
    " std_x_nt, std_y_nt, std_z_nt, total_nt, started, finished, status, unstable"
    " FROM steps WHERE session_id = ? ORDER BY idx, phase")
SESSION_VALUES = "SELECT source, status, source_sha256, tool_version FROM sessions WHERE id = ?"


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
        same = all(a.execute(query, (sa,)).fetchall() == b.execute(query, (sb,)).fetchall()
                   for query in (SESSION_VALUES, STEP_VALUES))
        sys.exit(0 if same else 1)
    else:
        sys.exit(f"dbtool.py: unknown command {what}")


if __name__ == "__main__":
    main()
