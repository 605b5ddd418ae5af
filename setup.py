"""Packaging hook: ship the top-level smv_templates/ inside the wheel as btm_verify/smv_templates.

Everything else is in pyproject.toml. The templates stay where the project layout
puts them (smv_templates/ at the top); an editable install reads them from there
(smv/emit.py `template_dir`), a wheel carries a copy made here.
"""
import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent


class BuildPyWithTemplates(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return  # the checkout's smv_templates/ is used directly
        target = Path(self.build_lib) / "btm_verify" / "smv_templates"
        target.mkdir(parents=True, exist_ok=True)
        for template in sorted((ROOT / "smv_templates").glob("*.j2")):
            shutil.copy2(template, target / template.name)


setup(cmdclass={"build_py": BuildPyWithTemplates})
