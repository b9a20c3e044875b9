"""The digest of the sources that compute results (cmake/source_digest.cmake).

A SHA-256 over each file's path and its code: its comments removed and every
run of whitespace made one space (one newline where it ends a preprocessor
directive), string and character literals kept as written. So an edit of a
comment or of the layout (clang-format's line breaks) leaves a build's
identity, its cached packings and the runs it may reuse as they were, and any
edit of the code changes it.

    python3 cmake/source_digest.py SOURCE_DIR   # prints the first 12 hex digits
"""

import hashlib
import pathlib
import re
import sys

IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
# A preprocessing number (digit separators and exponent signs included).
NUMBER = re.compile(r"\.?[0-9](?:[eEpP][+-]|[A-Za-z0-9_.'])*")
RAW_PREFIXES = ("R", "u8R", "uR", "UR", "LR")


def quoted_end(text, i):
    """The index after the string or character literal that opens at i (a
    lone quote, as in `#error don't`, to the end of its line: kept as text)."""
    quote = text[i]
    j = i + 1
    while j < len(text) and text[j] != quote:
        if text[j] == "\\":
            j += 1
        elif text[j] == "\n":
            return j
        j += 1
    return min(j + 1, len(text))


def code_of(text):
    """The text's code: comments out, whitespace runs as one space (one
    newline where a directive ends), literals as written."""
    out = []
    i, n = 0, len(text)
    line_start = True  # nothing but whitespace since the last newline
    in_directive = False
    pending = None  # the whitespace to emit before the next token: " " or "\n"

    def space(kind):
        nonlocal pending
        if pending != "\n":
            pending = kind

    def emit(s):
        nonlocal pending
        if pending is not None and out:
            out.append(pending)
        pending = None
        out.append(s)

    while i < n:
        c = text[i]
        if c == "\\" and text.startswith("\\\n", i):  # a continued line
            emit("\\\n")
            i += 2
            continue
        if c == "\n":
            if in_directive:
                space("\n")
                in_directive = False
            else:
                space(" ")
            line_start = True
            i += 1
            continue
        if c in " \t\r\f\v":
            space(" ")
            i += 1
            continue
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j  # the newline itself is handled above
            continue
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            space(" ")
            i = n if j < 0 else j + 2
            continue
        if line_start and c == "#":
            in_directive = True
        line_start = False
        m = IDENT.match(text, i)
        if m:
            word = m.group()
            if word in RAW_PREFIXES and text.startswith('"', m.end()):
                open_paren = text.find("(", m.end())
                delim = text[m.end() + 1 : open_paren]
                close = text.find(")" + delim + '"', open_paren)
                # Unterminated: the rest is kept as text.
                end = n if open_paren < 0 or close < 0 else close + len(delim) + 2
            elif text.startswith(("'", '"'), m.end()) and word in ("u8", "u", "U", "L"):
                end = quoted_end(text, m.end())
            else:
                end = m.end()
            emit(text[i:end])
            i = end
            continue
        m = NUMBER.match(text, i)
        if m:
            emit(m.group())
            i = m.end()
            continue
        if c in "'\"":
            end = quoted_end(text, i)
            emit(text[i:end])
            i = end
            continue
        emit(c)
        i += 1
    return "".join(out)


def digest(source_dir):
    root = pathlib.Path(source_dir)
    files = sorted(
        p for d in ("src", "app") for p in (root / d).rglob("*") if p.is_file()
    )
    listing = []
    for p in files:
        rel = p.relative_to(root).as_posix()
        # Any bytes: what is not UTF-8 goes through unchanged.
        text = p.read_bytes().decode("utf-8", "surrogateescape")
        code = code_of(text) if p.suffix in (".cpp", ".hpp", ".h", ".cc") else text
        code_bytes = code.encode("utf-8", "surrogateescape")
        listing.append(f"{rel} {hashlib.sha256(code_bytes).hexdigest()}\n")
    return hashlib.sha256("".join(listing).encode()).hexdigest()[:12]


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: source_digest.py SOURCE_DIR")
    print(digest(sys.argv[1]))
