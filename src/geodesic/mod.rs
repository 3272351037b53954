//! Fast-marching geodesic distances (paper §2.2).
