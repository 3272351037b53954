//! Mesh readers and writers (OBJ, OFF, PLY, STL).
