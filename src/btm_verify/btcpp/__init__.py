"""BehaviorTree.CPP XML in and out (docs/btcpp-import.md).

* `import_text(xml, nodes=(), leaves=None)` -> `Imported` (.bt text, line origins);
* `load_xml(xml, spec_files=(), nodes=(), leaves=None)` -> a checked `dsl.model.Model`
  whose nodes are located in the XML;
* `export_xml(model)` -> BT.CPP 4 XML text (Groot 2 compatible).
"""
from .exporter import export_xml
from .importer import Imported, import_text, load_xml

__all__ = ["Imported", "import_text", "load_xml", "export_xml"]
