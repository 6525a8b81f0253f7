#!/usr/bin/env python3
"""Turns the JSON of `inkgrid-bench --json FILE` into the Markdown of docs/benchmarks.md: the
workloads' table, the sweep lines and the method table, so that the page shows a run's figures
exactly as measured.

    tools/bench-to-markdown.py docs/benchmarks.json
"""
import json
import sys


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: bench-to-markdown.py BENCH.json")
    path = sys.argv[1]
    try:
        with open(path) as f:
            run = json.load(f)
    except OSError as e:
        sys.exit(f"{path}: cannot read: {e.strerror}")
    except ValueError as e:
        sys.exit(f"{path}: not JSON: {e}")
    if not isinstance(run, dict) or not {"workloads", "sweeps"} <= run.keys():
        sys.exit(f"{path}: not what inkgrid-bench --json writes (an object with workloads and "
                 "sweeps)")
    rows, sweeps = run["workloads"], run["sweeps"]

    def speedup(row, key):
        value = row[key]
        return "-" if value is None else f"{value['median']:.2f}"

    print("| workload | size | spp | triangles | load s | build s | render ms med [min-max] "
          "| M rays prim/shad/prb | Mrays/s | raw16 | raw8 | raw1 | ratio | 1->2 | unsh 1->2 "
          "| peak MB | B/tri | unshaded ms |")
    print("| --- " * 18 + "|")
    for r in rows:
        if r["workload"].startswith("method "):
            continue
        t = r["render_seconds"]
        # Memory per triangle means little for the small scenes: left blank, as the bench does.
        small = r["triangles"] < 10000
        memory = "|  |  |" if small else \
            f"| {r['peak_resident_bytes'] / 1048576:.1f} | {r['bytes_per_triangle']} |"
        print(f"| {r['workload']} | {r['width']}x{r['height']} | {r['spp']} | {r['triangles']:,} "
              f"| {r['load_seconds']:.3f} | {r['bvh_build_seconds']:.3f} "
              f"| {t['median'] * 1e3:.1f} [{t['min'] * 1e3:.1f}-{t['max'] * 1e3:.1f}] "
              f"| {r['primary_rays'] * 1e-6:.2f}/{r['shadow_rays'] * 1e-6:.2f}/"
              f"{r['outline_probe_rays'] * 1e-6:.2f} | {r['mrays_per_second']:.1f} "
              f"| {r['raw_packet16_mrays_per_second']:.1f} | {r['raw_packet8_mrays_per_second']:.1f} "
              f"| {r['raw_single_mrays_per_second']:.1f} | {r['ratio_to_fastest_raw']:.2f} "
              f"| {speedup(r, 'speedup_1_to_2_threads_rounds')} "
              f"| {speedup(r, 'unshaded_speedup_1_to_2_threads_rounds')} {memory} "
              f"{r['unshaded_frame_seconds'] * 1e3:.1f} |")

    print()
    for s in sweeps:
        def line(times, apart):
            figures = ", ".join(f"{ms:.1f}" for ms in s[times])
            return f"{figures} ms per megapixel: {s[apart]:.1f} % apart"
        # Runs before frames_per_round was written measured one frame of each size a round.
        frames = "/".join(str(f) for f in s.get("frames_per_round", [1] * len(s["workloads"])))
        print(f"    sweep {s['scene']:<13} "
              f"{line('render_ms_per_megapixel', 'render_apart_percent')} "
              f"(linear: within 10 %; sizes in turn, {frames} frames a round)")
        print(f"          {'':<13} {line('raw_ms_per_megapixel', 'raw_apart_percent')} "
              "inside Embree (the raw limit)")

    methods = [r for r in rows if r["workload"].startswith("method ")]
    if not methods:
        return
    default = next((r for r in methods if r["workload"] == "method coverage"), methods[0])
    base = default["render_seconds"]["median"]
    # The same methods measured again in turn at the end, where the run has them.
    in_turn = run.get("methods_in_turn") or {"workloads": [], "render_seconds": [],
                                             "vs_reference": []}
    again = dict(zip(in_turn["workloads"], zip(in_turn["render_seconds"], in_turn["vs_reference"])))
    print()
    print("| method | render ms (median) | vs. the default | in turn: ms, vs. the first "
          "| raw16, Mrays/s | 1->2 | unsh 1->2 |")
    print("| --- " * 7 + "|")
    for r in methods:
        ms = r["render_seconds"]["median"]
        turn = again.get(r["workload"])
        turn_text = f"{turn[0] * 1e3:.0f}, {turn[1]:.2f}" if turn else "-"
        print(f"| {r['workload'][len('method '):]} | {ms * 1e3:.0f} | {ms / base:.2f} "
              f"| {turn_text} | {r['raw_packet16_mrays_per_second']:.1f} "
              f"| {speedup(r, 'speedup_1_to_2_threads_rounds')} "
              f"| {speedup(r, 'unshaded_speedup_1_to_2_threads_rounds')} |")


if __name__ == "__main__":
    main()
