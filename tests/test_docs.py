"""The manual in docs/ builds with `mkdocs build --strict` (no broken links, every page in the nav)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_mkdocs_build_strict(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "-f", str(ROOT / "mkdocs.yml"),
         "-d", str(tmp_path / "site")],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert (tmp_path / "site" / "index.html").is_file()
    assert (tmp_path / "site" / "python-api" / "index.html").is_file()


def test_readme_is_a_front_door():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 200
    assert "DESIGN.md" not in text
    for page in ("language", "checking-and-engines", "architecture", "python-api"):
        assert f"docs/{page}.md" in text
        assert (ROOT / "docs" / f"{page}.md").is_file()


def test_files_named_in_the_docs_exist():
    """A module or test the manual names (`dsl/model.py`, `tests/ir/test_lower.py`) is really there."""
    import re

    name = re.compile(r"\b((?:src/btm_verify/)?(?:[a-z_]+/)+[a-z_0-9]+\.(?:py|lark|j2|toml|sh))\b")
    missing = []
    for page in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for path in set(name.findall(page.read_text())):
            rel = path.removeprefix("src/btm_verify/")
            if not any((base / rel).exists() for base in (ROOT, ROOT / "src" / "btm_verify")):
                missing.append(f"{page.name}: {path}")
    assert missing == []


def test_no_pointer_to_a_design_document_outside_the_repository():
    assert not (ROOT / "DESIGN.md").exists()
    files = [ROOT / "README.md", *(ROOT / "docs").glob("*.md"), *(ROOT / "src").rglob("*.py"),
             *(ROOT / "scripts").glob("*.py")]
    assert [str(f.relative_to(ROOT)) for f in files if "DESIGN.md" in f.read_text(encoding="utf-8")] == []
