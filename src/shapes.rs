//! Procedural meshes owned by the project.
