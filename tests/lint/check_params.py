#!/usr/bin/env python3
"""Every declared parameter is read somewhere (ctest `params_read`, so CI runs it).

A parameter is a config field bound to a key, in one of the two declaration forms of
common/params: `params.add(&config.field, {...})` (or add_int) and a table row
`{&Config::field, nullptr, "key", ...}` (common/params/param_table.h). A key whose field nothing
reads is an override that silently does nothing (`planning.replan_rate` was one). This check
finds, for each declared field name, a use outside the declarations (`.field`, `->field` or
`::field` in vehicle/, ground/ or common/, or the bare name in the struct's own methods) and fails naming the key's field and file when there is
none. It works on names, so a field that shares its name with a used one passes unseen: it
catches the dead key, not every dead key.
  tests/lint/check_params.py [repo root]       exit 0 clean, 1 unread fields
"""
import pathlib
import re
import sys

ADD = re.compile(r"\.add(?:_int)?\(\s*&\s*[\w.\->]*?(?:\.|->)(\w+(?:\[\w+\])?)\s*,")
ROW = re.compile(r"\{\s*(?:&\w+::(\w+)\s*,\s*nullptr|nullptr\s*,\s*&\w+::(\w+))\s*,")


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else
                        pathlib.Path(__file__).resolve().parents[2]).resolve()
    files = [p for top in ("vehicle", "ground", "common") for p in (root / top).rglob("*")
             if p.suffix in (".h", ".cpp") and p.is_file()]
    # String literals are not uses ("yaw_preview_s=" in an error message).
    texts = {p: re.sub(r'"(?:[^"\\\n]|\\.)*"', '""', p.read_text(errors="replace"))
             for p in files}
    declared = {}  # field name -> first declaring file
    for p, t in texts.items():
        for m in ADD.finditer(t):
            declared.setdefault(m.group(1).split("[")[0], p)
        for m in ROW.finditer(t):
            declared.setdefault(m.group(1) or m.group(2), p)
    unread = []
    for field, where in sorted(declared.items()):
        use = re.compile(r"(?:\.|->|::)" + re.escape(field) + r"\b")
        found = False
        for p, t in texts.items():
            for line in t.splitlines():
                if not use.search(line):
                    continue
                # The declarations themselves are not reads.
                if re.search(r"\.add(?:_int)?\(\s*&", line) or re.search(r"&\w+::" + field, line):
                    continue
                found = True
                break
            if found:
                break
        if not found:  # a bare use inside the struct's own member functions
            bare = re.compile(r"\b" + re.escape(field) + r"\b")
            member = re.compile(r"^\s*(?:double|int|bool)\s+" + re.escape(field) + r"\b")
            found = any(bare.search(line) and not member.search(line)
                        and not line.lstrip().startswith("//")
                        and not re.search(r"\.add(?:_int)?\(\s*&", line)
                        and not re.search(r"&\w+::" + field, line)
                        for t in texts.values() for line in t.splitlines())
        if not found:
            unread.append(f"{where.relative_to(root)}: parameter field '{field}' is declared but "
                          "never read: its key would do nothing")
    for u in unread:
        print(u)
    print(f"check_params: {len(declared)} declared fields, {len(unread)} never read")
    return 1 if unread else 0


if __name__ == "__main__":
    sys.exit(main())
