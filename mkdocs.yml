site_name: btm-verify
site_description: Design-time verification of Behavior Trees with contingency monitors
docs_dir: docs
site_dir: site
strict: true
theme: mkdocs
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - The .bt language: language.md
  - Monitors (LTL to Büchi to runtime): monitors.md
  - Checking and engines: checking-and-engines.md
  - The interpreter: interpreter.md
  - Runtime monitors and py_trees: runtime.md
  - IR and SMV: ir-and-smv.md
  - Python API: python-api.md
  - Architecture: architecture.md
  - Testing: testing.md
  - Libraries: libraries.md
  - Drone scenario and benchmarks: drone-benchmarks.md
  # Topic pages by other helpers: one nav line each, below this comment.
  - Node semantics (py_trees): semantics.md
  - Node semantics (BehaviorTree.CPP, Nav2): btcpp-semantics.md
  - BehaviorTree.CPP XML import/export, Nav2 specs: btcpp-import.md
  - Reports (HTML, JUnit), spec files, plots: reports.md
  - Campaigns (the check matrix on Dask): campaigns.md
  - The ABC engine (IC3/PDR, AIGER) and the portfolio: engines-abc.md
  - Migrating from BehaVerify (import .tree, per-spec timeouts): migrating-from-behaverify.md
  - Safety LTL specs as invariants (ABC, NuSMV INVARSPEC): specs-safety.md
