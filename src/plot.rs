//! PNG pictures (plotters, bitmap backend, embedded DejaVu Sans font: no system fonts needed).
