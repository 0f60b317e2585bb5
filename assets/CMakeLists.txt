# Generated assets: build outputs, never committed.
