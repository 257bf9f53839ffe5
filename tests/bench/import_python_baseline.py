#!/usr/bin/python3
"""The part of `screener-lab import` a user would otherwise script in Python.

Reads transcripts.jsonl, validates each line's fields, groups utterances by
conversation, sorts by turn, merges consecutive utterances of one speaker and
writes JSONL again -- everything the C++ import does EXCEPT question mapping
(TF-IDF) and the report, so its rate is an upper bound for a Python import.

Usage: import_python_baseline.py IN.jsonl OUT.jsonl
Prints: lines, turns, seconds (CPU), turns/s.
"""
import json
import sys
import time


def main() -> int:
    src, dst = sys.argv[1], sys.argv[2]
    t0 = time.process_time()
    conversations = {}
    order = []
    lines = 0
    with open(src, encoding="utf-8") as f:
        for raw in f:
            if not raw.strip():
                continue
            lines += 1
            obj = json.loads(raw)
            for key in ("participant", "conversation", "turn", "speaker", "text"):
                if key not in obj:
                    raise SystemExit(f"{src}:{lines}: missing field {key}")
            if obj["speaker"] not in ("interviewer", "participant"):
                raise SystemExit(f"{src}:{lines}: unknown speaker")
            conv = obj["conversation"]
            if conv not in conversations:
                conversations[conv] = []
                order.append(conv)
            conversations[conv].append(obj)
    turns = 0
    with open(dst, "w", encoding="utf-8") as out:
        for conv in order:
            utts = sorted(conversations[conv], key=lambda o: o["turn"])
            merged = []
            for u in utts:
                if merged and merged[-1]["speaker"] == u["speaker"]:
                    merged[-1]["text"] += " " + u["text"]
                else:
                    merged.append(dict(u))
            for i, u in enumerate(merged, 1):
                u["turn"] = i
                if u["speaker"] == "interviewer":
                    turns += 1
                out.write(json.dumps(u, ensure_ascii=False, separators=(",", ":")) + "\n")
    secs = time.process_time() - t0
    print(f"lines {lines} turns {turns} cpu_seconds {secs:.2f} turns_per_s {turns / secs:.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
