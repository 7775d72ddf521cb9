#!/usr/bin/env python3
"""Help that cannot drift (ctest help_flags): for every verb of the tool, the
flags its option table parses (tools/cmd_*.c: the `opts[]` table of the function
that calls parse_args("VERB", ...); merge and verify parse by hand), and the volume
flags (tools/args.c: volume_flag) where the verb takes them, must each appear in
`vxt VERB --help` and in docs/tool.md; and every flag `vxt VERB --help` names
must be one the verb parses.  usage: help_flags.py VXT SOURCE_DIR"""
import re
import subprocess
import sys

vxt, top = sys.argv[1], sys.argv[2]
# a flag as help text writes one: after a space, '[' or '|', before a space, ']', '|' or ','
FLAG = re.compile(r"(?:(?<=[\s\[|])|^)--?[a-z][a-z0-9-]*(?=[\s\]|,]|$)", re.M)
# internal forms the tool rewrites a flag to before parsing (cmd_bake.c: albedo_forms)
INTERNAL = {"--albedo-rgb"}


def read(path):
    return open(f"{top}/{path}").read()


def volume_flags():
    src = read("tools/args.c")
    body = src[src.index("int volume_flag("):]
    body = body[: body.index("\n}\n")]
    return set(re.findall(r'"(--[a-z-]+)"', body))


def functions(src):
    """(name, body) of each top-level function in a C file."""
    for m in re.finditer(r"^(?:static )?\w[\w \*]* (\w+)\([^;{]*\)\s*\{", src, re.M):
        end = src.find("\n}\n", m.end())
        yield m.group(1), src[m.end(): end if end > 0 else len(src)]


def parsed_flags():
    """verb -> (list of options, each the tuple of its names; takes volume flags)"""
    verbs = {}
    for name in ["bake", "info", "trace", "render", "eval", "export", "merge"]:
        src = read(f"tools/cmd_{name}.c")
        for fn, body in functions(src):
            m = re.search(r'parse_args\("(\w+)",.*?,\s*(&va|NULL)\s*,', body)
            if m:
                table = body[body.index("opts[]") : body.index("parse_args(")]
                rows = re.finditer(r'\{"(-[^"]+)",\s*(?:"(-[^"]+)"|NULL)', table)
                opts = [tuple(f for f in r.groups() if f) for r in rows]
                verbs[m.group(1)] = ([o for o in opts if o[0] not in INTERNAL], m.group(2) == "&va")
        m = re.search(r"static void merge_args\(.*?\n\}\n", src, re.S) if name == "merge" else None
        if m:
            opts = re.findall(r'!strcmp\(a, "(-[^"]+)"\) \|\| !strcmp\(a, "(-[^"]+)"\)', m.group(0))
            verbs["merge"] = ([o for o in opts if "--help" not in o], False)
    return verbs


def main():
    vol = volume_flags()
    doc = read("docs/tool.md")
    bad = []
    verbs = parsed_flags()
    for verb in ["bake", "info", "trace", "render", "eval", "export", "merge"]:
        if verb not in verbs:
            bad.append(f"{verb}: no option table found (scripts/help_flags.py cannot read tools/cmd_{verb}.c)")
            continue
        opts, takes_vol = verbs[verb]
        out = subprocess.run([vxt, verb, "--help"], capture_output=True, text=True).stdout
        # the verb's own lines: up to the shared SCENE / VOLUME notes
        own = out.split("\nSCENE is text")[0]
        shown_all, shown = set(FLAG.findall(out)), set(FLAG.findall(own))
        if takes_vol:
            opts = opts + [(f,) for f in sorted(vol)]
        names = {n for o in opts for n in o}
        for o in opts:  # an option is documented by any of its names
            if not shown_all & set(o):
                bad.append(f"{verb}: parses {'/'.join(o)} but `vxt {verb} --help` does not show it")
            if not any(re.search(r"(?<![\w-])" + re.escape(n) + r"(?![\w-])", doc) for n in o):
                bad.append(f"{verb}: parses {'/'.join(o)} but docs/tool.md does not name it")
        for f in sorted(shown - names - {"-h", "--help", "--version"}):
            bad.append(f"{verb}: `vxt {verb} --help` shows {f}, which it does not parse")
    for b in bad:
        print("help_flags:", b)
    print(f"help_flags: {len(verbs)} verbs, {sum(len(v[0]) for v in verbs.values())} options, "
          f"{len(vol)} volume flags, {len(bad)} problems")
    return 1 if bad else 0


sys.exit(main())
