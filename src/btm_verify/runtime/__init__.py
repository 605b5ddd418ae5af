"""Runtime side: standalone Python / C99 monitors and the tree on py_trees.

    generate_python_monitor(decl, monitor, model=None) -> str
    generate_c_monitor(decl, monitor, model=None) -> (header, source)
    generate_c_driver(decl, monitor, model=None) -> str   # stdin test driver
    build_package(model, monitors, out_dir, package=None) -> Path
"""
from .c_monitor import generate_c_driver, generate_c_monitor
from .pytrees_build import build_package, used_monitors
from .python_monitor import generate_python_monitor, load_python_monitor, monitor_variables

__all__ = ["generate_c_driver", "generate_c_monitor", "build_package", "used_monitors",
           "generate_python_monitor", "load_python_monitor", "monitor_variables"]
