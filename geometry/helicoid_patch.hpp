#pragma once
/// Exact areas of helicoid patches (front-face sectors for the helicoid pressure and heat flux).
///
/// The helicoid (rho cos t, rho sin t, z0 + c t) has area element |X_rho x X_t| = sqrt(rho^2 + c^2),
/// so a patch of angular span dtheta between radii rho0 and rho1 has area
///   dtheta * [F(rho1) - F(rho0)],  F(rho) = rho/2 sqrt(rho^2 + c^2) + c^2/2 ln(rho + sqrt(rho^2 + c^2))
/// (ARCHITECTURE.md §8).  c = pitch / (2 pi) (m/rad), radii in m, angles in rad, areas in m^2.

namespace pressdem {

/// F(rho) (m^2/rad): antiderivative of sqrt(rho^2 + c^2) in rho.
double helicoid_area_primitive(double rho, double c) noexcept;

/// Area (m^2) of the helicoid patch of angular span dtheta (rad) between radii rho0 <= rho1 (m).
double helicoid_patch_area(double dtheta, double rho0, double rho1, double c) noexcept;

/// Area (m^2) of sector `sector` (0, 1, ...) of a front face of angular length face_angle (rad),
/// sectors of width sector_angle (rad) counted back from the thread's end (sector 0 at the end).
/// A sector reaching past the face's start is cut there; one beyond it has area 0.
double helicoid_sector_area(int sector, double sector_angle, double face_angle, double rho0, double rho1,
                            double c) noexcept;

/// Writes the areas of sectors 0 .. count-1 (see helicoid_sector_area) to out.
void helicoid_sector_areas(double sector_angle, double face_angle, double rho0, double rho1, double c,
                           double* out, int count) noexcept;

}  // namespace pressdem
