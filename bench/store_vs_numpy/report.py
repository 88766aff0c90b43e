"""Prints store_vs_numpy.sh's results (a TSV of size, run, metric, value) as Markdown tables,
with the median over the runs of each figure.

    python3 report.py RESULTS.tsv
"""
import collections
import statistics
import sys


def seconds(v):
    return f"{v * 1000:.3g} ms" if v < 0.1 else f"{v:.3g} s"


def mib(kib):
    return f"{kib / 1024:.0f} MiB" if kib >= 10 * 1024 else f"{kib / 1024:.3g} MiB"


def main():
    values = collections.defaultdict(list)
    info = {}
    runs = collections.defaultdict(set)
    for line in open(sys.argv[1]):
        size, run, metric, value = line.rstrip("\n").split("\t")
        runs[int(size)].add(run)
        if metric.startswith("info_"):
            info[(int(size), metric)] = value
        else:
            values[(int(size), metric)].append(float(value))

    for size in sorted(runs):
        def m(metric):
            v = values.get((size, metric))
            return statistics.median(v) if v else None

        def failed(*names):
            for name in names:
                why = info.get((size, f"info_{name}_failed"))
                if why:
                    return f"failed: {why}"
            return "failed"

        def cell(fmt, value, *names):
            return fmt(value) if value is not None else failed(*names)

        def ratio(a, b):
            if a is None or not b:
                return "-"
            r = a / b
            return f"{r:.2f}x" if r < 1 else f"{r:.1f}x" if r < 10 else f"{r:.0f}x"

        rig_import, py_import, sq_import = m("rig_import_s"), m("py_import_s"), m("sqlite_import_s")
        rig_fit, np_fit = m("rig_fit_s"), m("np_fit_s")
        # import + fit: the median of the runs' sums (runs whose import and fit both worked)
        both = [i + f for i, f in zip(values.get((size, "rig_import_s"), []),
                                      values.get((size, "rig_fit_s"), []))]
        rig_both = statistics.median(both) if both else None
        rig_rss, np_rss = m("rig_fit_kib"), m("np_fit_kib")
        fit_bytes = m("fit_bytes")
        rate = lambda s: f"{size / s:,.0f} a second"
        exp = len(str(size)) - 1
        title = f"10^{exp}" if size == 10 ** exp else f"{size}"
        rows = [
            ("import", cell(seconds, rig_import, "rig_import"),
             cell(seconds, py_import, "py_import"), ratio(rig_import, py_import)),
            ("import + fit", cell(seconds, rig_both, "rig_import", "rig_fit"),
             cell(seconds, np_fit, "np_fit"), ratio(rig_both, np_fit)),
            ("fit, peak RSS", cell(mib, rig_rss, "rig_fit"), cell(mib, np_rss, "np_fit"),
             ratio(rig_rss, np_rss)),
            ("import rate (the script: the sqlite3 shell's `.import`)",
             cell(rate, rig_import, "rig_import"), cell(rate, sq_import, "sqlite_import"),
             ratio(rig_import, sq_import)),
            ("`rig fit` time", cell(seconds, rig_fit, "rig_fit"), "", ""),
            ("database growth per stored fit",
             cell(lambda b: f"{b / 1e6:.3g} MB ({b / size:.0f} bytes a reading)", fit_bytes,
                  "rig_fit"), "", ""),
            ("`rig show` time, peak RSS",
             cell(lambda s: f"{seconds(s)}, {mib(m('rig_show_kib'))}", m("rig_show_s"), "rig_show"),
             "", ""),
            ("`rig sessions` time, peak RSS",
             cell(lambda s: f"{seconds(s)}, {mib(m('rig_sessions_kib'))}", m("rig_sessions_s"),
                  "rig_sessions"), "", ""),
        ]
        print(f"| {title} readings (median of {len(runs[size])}) | rig | the script | ratio |")
        print("|---|---|---|---|")
        for row in rows:
            print("| " + " | ".join(row) + " |")
        print()
        load = values.get((size, "load1"))
        if load:
            print(f"1-minute load average before each command: {min(load):.2f} to {max(load):.2f}"
                  f" ({len(runs[size])} runs)."
                  " About 1 is this benchmark itself; well above, other work shared the cores.")
        print(f"Same problem: after RMS {info.get((size, 'info_rig_after_rms_nT'), '?')} nT (rig)"
              f" and {info.get((size, 'info_np_after_rms_nT'), '?')} nT (numpy); the script's"
              f" import stored {info.get((size, 'info_same_steps'), '?')}.")
        print()


if __name__ == "__main__":
    main()
