#!/usr/bin/env python3
"""Every declared parameter is read somewhere (ctest `params_read`, so CI runs it).

A parameter is a config field bound to a key, in one of the two declaration forms of
common/params: `params.add(&config.field, {...})` (or add_int) and a table row
`{&Config::field, nullptr, "key", ...}` (common/params/param_table.h). A key whose field nothing
reads is an override that silently does nothing (`planning.replan_rate` was one). This check
finds, for each declared field name, a use outside the declarations (`.field`, `->field` or
`::field` in vehicle/, ground/ or common/, comments and the declarations themselves cut out, or
the bare name in the header that declares the member: its own methods) and fails naming the key's field and file when there is
none. It works on names, so a field that shares its name with a used one passes unseen: it
catches the dead key, not every dead key.
  tests/lint/check_params.py [repo root]       exit 0 clean, 1 unread fields
"""
import pathlib
import re
import sys

ADD = re.compile(r"\.add(?:_int)?\(\s*&\s*[\w.\->]*?(?:\.|->)(\w+(?:\[\w+\])?)\s*,")
ROW = re.compile(r"\{\s*(?:&\w+::(\w+)\s*,\s*nullptr|nullptr\s*,\s*&\w+::(\w+))\s*,")
CALL = re.compile(r"\.add(?:_int)?\(")
MIN_FIELDS = 100  # far fewer means the patterns no longer match the code: fail, do not pass


def strip_comments_and_strings(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r'"(?:[^"\\\n]|\\.)*"', '""', text)  # "yaw_preview_s=" in a message
    return re.sub(r"//[^\n]*", "", text)


def without_declarations(text):
    """The text with every add(...) call (over any number of lines) and table member pointer cut."""
    out, pos = [], 0
    for m in CALL.finditer(text):
        if m.start() < pos:
            continue
        depth, i = 0, m.end() - 1
        while i < len(text):
            depth += {"(": 1, ")": -1}.get(text[i], 0)
            if depth == 0:
                break
            i += 1
        out.append(text[pos:m.start()])
        pos = i + 1
    out.append(text[pos:])
    return re.sub(r"&\w+::\w+", "", "".join(out))


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else
                        pathlib.Path(__file__).resolve().parents[2]).resolve()
    files = [p for top in ("vehicle", "ground", "common") for p in (root / top).rglob("*")
             if p.suffix in (".h", ".cpp") and p.is_file()]
    texts = {p: strip_comments_and_strings(p.read_text(errors="replace")) for p in files}
    uses = {p: without_declarations(t) for p, t in texts.items()}
    declared = {}  # field name -> first declaring file
    for p, t in texts.items():
        for m in ADD.finditer(t):
            declared.setdefault(m.group(1).split("[")[0], p)
        for m in ROW.finditer(t):
            declared.setdefault(m.group(1) or m.group(2), p)
    if len(declared) < MIN_FIELDS:
        print(f"check_params: only {len(declared)} declared fields found (expected >= "
              f"{MIN_FIELDS}): the declaration patterns no longer match the code")
        return 2
    unread = []
    for field, where in sorted(declared.items()):
        member = re.compile(r"^\s*(?:double|int|bool)\s+" + re.escape(field) + r"\b", re.M)
        qualified = re.compile(r"(?:\.|->|::)" + re.escape(field) + r"\b")
        bare = re.compile(r"\b" + re.escape(field) + r"\b")
        found = any(qualified.search(u) for u in uses.values())
        if not found:  # a bare use inside the struct's own methods, in the header declaring it
            found = any(bare.search(member.sub("", uses[p])) for p, t in texts.items()
                        if member.search(t))
        if not found:
            unread.append(f"{where.relative_to(root)}: parameter field '{field}' is declared but "
                          "never read: its key would do nothing")
    for u in unread:
        print(u)
    print(f"check_params: {len(declared)} declared fields, {len(unread)} never read")
    return 1 if unread else 0


if __name__ == "__main__":
    sys.exit(main())
