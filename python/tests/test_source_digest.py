"""The build's source digest (cmake/source_digest.py): the code of src/ and
app/, not their comments or layout, names a build's results and packings."""

import pathlib
import shutil
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "cmake"))
from source_digest import code_of  # noqa: E402


def sources():
    return sorted(p for d in ("src", "app") for p in (ROOT / d).rglob("*.[ch]pp"))


@pytest.mark.skipif(shutil.which("g++") is None, reason="needs g++")
def test_the_code_is_what_the_compiler_reads_once_the_comments_are_gone():
    # g++ -fpreprocessed removes the comments and expands nothing: every
    # source, its tokens the same as code_of's (whitespace aside).
    for p in sources():
        gcc = subprocess.run(
            ["g++", "-std=c++20", "-fpreprocessed", "-dD", "-E", "-P", "-x", "c++", str(p)],
            capture_output=True, text=True, check=True).stdout
        ours = code_of(p.read_text()).replace("#pragma once", "", 1)  # g++ drops it
        assert " ".join(gcc.split()) == " ".join(ours.split()), p


def test_literals_are_code_and_comments_are_not():
    text = (
        '#include <x> // a comment\n'
        '#define TWICE(a) ((a) + \\\n  (a))  /* one more */\n'
        'const char* s = "// not a comment /* nor this */";  // but this\n'
        "char q = '\"'; char b = '\\\\';  /* a \"quote\" in a comment */\n"
        'auto r = R"x(raw // kept )" still)x";\n'
        "long n = 1'000'000; double e = 1.5e+06; auto u = u8\"//\";\n"
        "int /* between */ k  =\n\n   2;\n"
    )
    assert code_of(text) == (
        "#include <x>\n"
        "#define TWICE(a) ((a) + \\\n (a))\n"
        'const char* s = "// not a comment /* nor this */"; '
        "char q = '\"'; char b = '\\\\'; "
        'auto r = R"x(raw // kept )" still)x"; '
        "long n = 1'000'000; double e = 1.5e+06; auto u = u8\"//\"; "
        "int k = 2;"
    )


def test_a_directive_ends_at_its_newline():
    # The same tokens, another program: the newline after a directive is code.
    assert code_of("#define A 1\nint x;") != code_of("#define A 1 int x;")
    assert code_of("#define A 1 // one\nint x;") == code_of("#define A 1\nint x;")


def cmake_digest(source_dir, tmp_path):
    out = tmp_path / "source_digest.hpp"
    subprocess.run(["cmake", f"-DSOURCE_DIR={source_dir}", f"-DOUT={out}", "-P",
                    str(ROOT / "cmake" / "source_digest.cmake")], check=True)
    text = out.read_text()
    return text[text.index('"') + 1:text.rindex('"')]


@pytest.mark.skipif(shutil.which("cmake") is None, reason="needs cmake")
def test_a_comment_or_the_layout_leaves_the_digest_and_any_code_changes_it(tmp_path):
    tree = tmp_path / "tree"
    for d in ("src", "app"):
        shutil.copytree(ROOT / d, tree / d)
    before = cmake_digest(tree, tmp_path)
    assert len(before) == 12 and all(c in "0123456789abcdef" for c in before)
    law = tree / "src" / "physics" / "bond_law.hpp"
    original = law.read_text()

    def digest_with(text):
        law.write_text(text)
        return cmake_digest(tree, tmp_path)

    # A comment edited, one added, a line broken where clang-format might.
    edited = original.replace("//", "// (edited)", 1) + "\n// a note at the end\n"
    edited = edited.replace("namespace rockdem {", "namespace\n    rockdem {", 1)
    assert edited != original
    assert digest_with(edited) == before
    # Any code: a line, a number in it, a space inside a string literal.
    with_code = original + '\nconstexpr double kProbe = 0.5;\nconst char* kNote = "a b";\n'
    probed = digest_with(with_code)
    assert probed != before
    assert digest_with(with_code.replace("kProbe = 0.5", "kProbe = 0.25")) not in (before, probed)
    assert digest_with(with_code.replace('"a b"', '"a  b"')) not in (before, probed)
    assert digest_with(original) == before


def test_any_text_has_a_digest(tmp_path):
    # A lone quote (in a directive), an unterminated comment, bytes that are
    # not UTF-8: kept as text, never a failed build.
    from source_digest import digest
    assert code_of("#error don't\nint x; /* open") == "#error don't\nint x;"
    (tmp_path / "src").mkdir()
    (tmp_path / "app").mkdir()
    source = tmp_path / "src" / "a.cpp"
    source.write_bytes(b"int x = 1; // caf\xe9\n")
    latin1 = digest(tmp_path)
    source.write_bytes(b"int x = 1; // cafe\n")
    assert digest(tmp_path) == latin1  # in a comment
    source.write_bytes(b'const char* s = "caf\xe9";\n')
    assert digest(tmp_path) != latin1
