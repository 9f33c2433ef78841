"""docs/python.md documents every public name: each of ofnav.__all__, each public member of its
classes (as `Class.member`), and each enum value."""

import inspect
import re

import ofnav


def test_every_public_name_is_documented(source_dir):
    text = (source_dir / "docs" / "python.md").read_text()
    text = re.sub(r"```.*?```", "", text, flags=re.S)  # the inline code only, not the examples
    code = set(re.findall(r"`([^`]+)`", text))
    spans = " ".join(code)
    missing = []
    for name in ofnav.__all__:
        obj = getattr(ofnav, name)
        if not re.search(rf"\b{re.escape(name)}\b", spans):
            missing.append(name)
        if not inspect.isclass(obj) or issubclass(obj, BaseException):
            continue
        members = getattr(obj, "__members__", None)
        if members is not None and not isinstance(members, property):  # an enum: its values
            missing += [f"{name}.{v}" for v in members if not re.search(rf"\b{v}\b", spans)]
            continue
        for member in dir(obj):
            if member.startswith("_"):
                continue
            if f"{name}.{member}" not in spans:
                missing.append(f"{name}.{member}")
    assert not missing, f"not in docs/python.md: {missing}"


def test_every_public_class_has_its_own_repr():
    plain = [n for n in ofnav.__all__
             if inspect.isclass(getattr(ofnav, n)) and getattr(ofnav, n).__repr__ is object.__repr__]
    assert not plain


def test_the_module_docstring_and_public_callables_have_docstrings():
    assert ofnav.__doc__ and "run_episode" in ofnav.__doc__
    undocumented = [n for n in ofnav.__all__
                    if callable(getattr(ofnav, n)) and not (getattr(ofnav, n).__doc__ or "").strip()]
    assert not undocumented


def test_the_type_stubs_of_the_module_are_current(tmp_path, source_dir):
    # python/ofnav/_core.pyi is mypy's stubgen output for this build's module.
    import subprocess
    import sys

    # Debian's mypy is compiled (mypyc): `python3 -m mypy.stubgen` does not run, its main() does.
    subprocess.run([sys.executable, "-c", "import sys; from mypy.stubgen import main; main(sys.argv[1:])",
                    "-m", "ofnav._core", "-o", str(tmp_path)], check=True, capture_output=True)
    fresh = (tmp_path / "ofnav" / "_core.pyi").read_text()
    shipped = (source_dir / "python" / "ofnav" / "_core.pyi").read_text()
    assert fresh == shipped, ("python/ofnav/_core.pyi is stale: regenerate it with "
                              "PYTHONPATH=build/python stubgen -m ofnav._core -o python")
