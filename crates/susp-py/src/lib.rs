//! Python bindings (built by maturin); see the Python issue.
