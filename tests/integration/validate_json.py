#!/usr/bin/python3
"""Validates a JSON file (or every line of a JSONL file) against a JSON Schema.

Usage: validate_json.py SCHEMA FILE [--jsonl]
Exit 0 when valid; 1 with the first error (file:line) otherwise.
"""
import json
import sys

import jsonschema


def main() -> int:
    schema_path, path = sys.argv[1], sys.argv[2]
    jsonl = "--jsonl" in sys.argv[3:]
    with open(schema_path, encoding="utf-8") as f:
        schema = json.load(f)
    validator = jsonschema.Draft202012Validator(schema)
    with open(path, encoding="utf-8") as f:
        docs = [(i + 1, line) for i, line in enumerate(f) if line.strip()] if jsonl else [(1, f.read())]
    for line_no, text in docs:
        errors = sorted(validator.iter_errors(json.loads(text)), key=lambda e: e.path)
        if errors:
            print(f"{path}:{line_no}: {errors[0].message}", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
