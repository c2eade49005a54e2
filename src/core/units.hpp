// Unit conversions. pumpsim is SI inside; these are used only at the edges (CSV headers, CLI flags,
// printed tables), where the unit is part of the name (diameter_mm, --flow-m3h).
#pragma once

namespace pumpsim::units {

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double gravity_m_s2 = 9.81;  // standard value used by the pumping literature

constexpr double mm_to_m(double mm) { return mm * 1e-3; }
constexpr double m_to_mm(double m) { return m * 1e3; }
constexpr double m3h_to_m3s(double m3h) { return m3h / 3600.0; }
constexpr double m3s_to_m3h(double m3s) { return m3s * 3600.0; }
constexpr double mpa_to_pa(double mpa) { return mpa * 1e6; }
constexpr double pa_to_mpa(double pa) { return pa * 1e-6; }
constexpr double deg_to_rad(double deg) { return deg * pi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / pi; }
constexpr double gpa_to_pa(double gpa) { return gpa * 1e9; }

}  // namespace pumpsim::units
