#!/usr/bin/env python3
"""Mutation campaign on sonarslam's readers (issue 11): corrupt copies of the poles rawlog
(bit flips, truncations, splices, huge length fields) and of config/default.ini (NaN,
infinities, negatives, empty, garbage values) through `sonarslam slam`. Every case must end
within 5 s and 512 MB with exit status 0 (the input was still valid) or 2 (a usage error with a
message), and a failing case must leave no output file. Prints one line per failure and a
summary table (Markdown); exits 1 when any case broke a rule.

    tools/mutation_campaign.py [--build build] [--cases 1000] [--seed 1] [--jobs 2]
"""
import argparse
import concurrent.futures
import gzip
import os
import random
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIME_LIMIT_S = 5.0
MEMORY_LIMIT_KB = 512 * 1024


def rawlog_mutants(data, rng, count):
    """Yields (kind, bytes) for `count` corrupt copies of the uncompressed rawlog `data`."""
    range_counts = [m.end() + 13 for m in re.finditer(b"CObservationRange", data)]
    kinds = ["flip1", "flip10", "flip100", "truncate", "splice", "huge_length"]
    for k in range(count):
        kind = kinds[k % len(kinds)]
        d = bytearray(data)
        if kind.startswith("flip"):
            for _ in range(int(kind[4:])):
                i = rng.randrange(len(d) * 8)
                d[i // 8] ^= 1 << (i % 8)
        elif kind == "truncate":
            d = d[: rng.randrange(1, len(d))]
        elif kind == "splice":
            a, b = sorted(rng.sample(range(len(d)), 2))
            n = rng.randrange(1, min(4096, len(d) - b))
            d[a : a + n] = d[b : b + n]
        else:  # a measurement count, or any 32-bit word, set to a huge value
            at = rng.choice(range_counts) if rng.random() < 0.7 else rng.randrange(len(d) - 4)
            d[at : at + 4] = struct.pack("<I", rng.choice([1 << 20, 1 << 24, 1 << 26, 1 << 28, 0xFFFFFFFF]))
        yield kind, bytes(d)


def ini_mutants(text, rng, count):
    """Yields (kind, text) for `count` copies of the INI with one value replaced."""
    lines = text.splitlines()
    keyed = [i for i, line in enumerate(lines) if re.match(r"^\s*[a-z_0-9]+\s*=", line)]
    values = ["nan", "NaN", "inf", "-inf", "-1", "-1e308", "1e308", "", "garbage", "1e", "0x10", "1,2", "true"]
    for k in range(count):
        i = rng.choice(keyed)
        value = values[k % len(values)]
        key = lines[i].split("=")[0].strip()
        mutated = list(lines)
        mutated[i] = f"{key} = {value}"
        yield f"ini:{value or 'empty'}", "\n".join(mutated) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default=os.path.join(REPO, "build"))
    parser.add_argument("--cases", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    args = parser.parse_args()
    program = os.path.join(args.build, "bin", "sonarslam")
    if not os.access(program, os.X_OK):
        sys.exit(f"mutation_campaign.py: {program} is not built")
    rng = random.Random(args.seed)
    data = gzip.open(os.path.join(REPO, "datasets", "poles.rawlog")).read()
    ini = open(os.path.join(REPO, "config", "default.ini")).read()
    work = tempfile.mkdtemp(prefix="sonarslam-mutants-")
    rawlog_cases = args.cases * 3 // 4
    cases = []
    for n, (kind, mutant) in enumerate(rawlog_mutants(data, rng, rawlog_cases)):
        folder = os.path.join(work, f"case{n}")
        os.makedirs(folder)
        path = os.path.join(folder, "poles.rawlog")
        open(path, "wb").write(mutant)
        cases.append((kind, path, None, folder))
    good = os.path.join(work, "poles.rawlog")
    open(good, "wb").write(data)
    for n, (kind, text) in enumerate(ini_mutants(ini, rng, args.cases - rawlog_cases)):
        folder = os.path.join(work, f"ini{n}")
        os.makedirs(folder)
        path = os.path.join(folder, "mutant.ini")
        open(path, "w").write(text)
        cases.append((kind, good, path, folder))

    def measured(case):
        kind, rawlog, config, folder = case
        # /usr/bin/time reports the child's peak resident memory.
        out = os.path.join(folder, "out")
        command = ["/usr/bin/time", "-f", "%M", program, "slam", "--rawlog", rawlog, "--out", out]
        if config:
            command += ["--config", config]
        start = time.monotonic()
        try:
            p = subprocess.run(command, capture_output=True, timeout=TIME_LIMIT_S * 4)
            hung = False
            code = p.returncode
            err = p.stderr.decode("utf-8", "replace")
        except subprocess.TimeoutExpired:
            hung, code, err = True, None, ""
        seconds = time.monotonic() - start
        lines = err.strip().splitlines()
        peak_kb = int(lines[-1]) if lines and lines[-1].isdigit() else 0
        message = "\n".join(lines[:-1])
        wrote = os.path.isdir(out) and any(os.scandir(out))
        problems = []
        if hung:
            problems.append("hang")
        elif code not in (0, 2):
            problems.append(f"exit {code}")
        if seconds > TIME_LIMIT_S:
            problems.append(f"{seconds:.1f} s")
        if peak_kb > MEMORY_LIMIT_KB:
            problems.append(f"{peak_kb // 1024} MB")
        if code == 2 and "sonarslam" not in message:
            problems.append("no message")
        if code == 2 and wrote:
            problems.append("wrote output")
        return kind, code, seconds, peak_kb, problems, message, folder

    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for done, result in enumerate(pool.map(measured, cases), 1):
            results.append(result)
            kind, code, seconds, peak_kb, problems, message, folder = result
            if problems:
                print(f"FAIL {kind} {folder}: {', '.join(problems)}: {message[:200]}", flush=True)
            if done % 100 == 0:
                print(f"{done} / {len(cases)} cases", file=sys.stderr, flush=True)

    kinds = sorted({r[0] for r in results})
    print("| mutation | cases | valid (exit 0) | rejected (exit 2) | broke a rule | slowest [s] | largest peak [MB] |")
    print("|---|---|---|---|---|---|---|")
    for kind in kinds:
        rows = [r for r in results if r[0] == kind]
        print(f"| {kind} | {len(rows)} | {sum(r[1] == 0 for r in rows)} | {sum(r[1] == 2 for r in rows)}"
              f" | {sum(bool(r[4]) for r in rows)} | {max(r[2] for r in rows):.2f}"
              f" | {max(r[3] for r in rows) / 1024:.0f} |")
    failures = sum(bool(r[4]) for r in results)
    print(f"\n{len(results)} cases, {failures} broke a rule (limits: {TIME_LIMIT_S:.0f} s, "
          f"{MEMORY_LIMIT_KB // 1024} MB, exit 0 or 2, a message and no output on failure)")
    if failures == 0:
        shutil.rmtree(work)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
