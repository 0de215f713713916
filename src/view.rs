//! Views (Radiance image.c).
