"""The graph as a whole: its manifest, configuration checker, launcher, in-process harness and offline runner."""
