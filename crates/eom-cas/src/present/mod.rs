//! Presentation (see the module docs).
