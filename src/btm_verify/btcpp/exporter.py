def export_xml(model): raise RuntimeError
