"""The import a lab engineer would script instead of `rig import`: the csv module and sqlite3
executemany, into rig's own schema, storing the readings as rows of its steps table, as rig
itself did for an import before schema v6 (one session; per CSV row a 'reference' and a
'carrier' step, completed, with the same idx and label). rig reads such a session as it reads
its own; since v6 rig stores an import in reading_blocks, and dbtool.py same-steps compares
the two.

The database must already hold rig's schema (the benchmark makes it with a small `rig import`).

    python3 py_import.py FILE.csv DB
"""
import csv
import datetime
import hashlib
import sqlite3
import sys

STEP_INSERT = (
    "INSERT INTO steps (session_id, phase, idx, label, reading_set, cmd_phi_deg, cmd_gamma_deg,"
    " cmd_theta_deg, mean_x_nt, mean_y_nt, mean_z_nt, total_nt, status)"
    " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, 'completed')")


def now():
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%S.%f")[:-3] + "Z"


def main():
    path, db_path = sys.argv[1], sys.argv[2]
    with open(path, "rb") as f:
        sha256 = hashlib.sha256(f.read()).hexdigest()
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = [h.strip() for h in next(reader)]
        col = {name: i for i, name in enumerate(header)}
        vector = "ref_x" in col
        rows = []
        for idx, r in enumerate(reader):
            label, rset = r[col["label"]], r[col["set"]].lower()
            att = (float(r[col["phi_deg"]]), float(r[col["gamma_deg"]]),
                   float(r[col["theta_deg"]]))
            if vector:
                ref = (float(r[col["ref_x"]]), float(r[col["ref_y"]]), float(r[col["ref_z"]]),
                       None)
            else:
                ref = (None, None, None, float(r[col["ref_total"]]))
            meas = (float(r[col["meas_x"]]), float(r[col["meas_y"]]), float(r[col["meas_z"]]),
                    None)
            rows.append(("reference", idx, label, rset) + att + ref)
            rows.append(("carrier", idx, label, rset) + att + meas)

    db = sqlite3.connect(db_path)
    db.execute("PRAGMA foreign_keys = ON")  # as rig opens it
    with db:  # one transaction
        (version,) = db.execute("SELECT tool_version FROM sessions ORDER BY id LIMIT 1").fetchone()
        t = now()
        cur = db.execute(
            "INSERT INTO sessions (created, updated, source, source_file, source_sha256,"
            " tool_version) VALUES (?, ?, 'import', ?, ?, ?)", (t, t, path, sha256, version))
        session = cur.lastrowid
        db.executemany(STEP_INSERT, ((session,) + row for row in rows))
        db.execute("UPDATE sessions SET status = 'completed', updated = ? WHERE id = ?",
                   (now(), session))
    db.close()
    print(session)


if __name__ == "__main__":
    main()
