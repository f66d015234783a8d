#include "shearjam/observable_table.hpp"

namespace shearjam {
namespace {

using E = ObservableRow::Estimate;
using Get = double (*)(const Sample&);

// Per-sample inputs.
double strain(const Sample& s) { return s.strain; }
template <int K> double p_el(const Sample& s) { return s.p_el[K]; }
template <int K> double p_dis(const Sample& s) { return s.p_dis[K]; }
template <int K> double p_tot(const Sample& s) { return s.p_el[K] + s.p_dis[K]; }
double energy(const Sample& s) { return s.energy; }
double Z(const Sample& s) { return s.Z; }
template <int K> double contacts(const Sample& s) { return s.contacts[K]; }
double nem_c(const Sample& s) { return s.nematic_c; }
double nem_s(const Sample& s) { return s.nematic_s; }
double rotation(const Sample& s) { return s.rotation_rate; }
double nonrattlers(const Sample& s) { return s.nonrattlers; }
double z_nr(const Sample& s) { return s.z_nr; }
double z_nr_once(const Sample& s) { return s.z_nr_once; }
double ends(const Sample& s) { return s.ends; }
double ends_flat(const Sample& s) { return s.ends_flat; }
template <int M> double cos_m(const Sample& s) { return s.cos_m[M]; }
template <int M> double sin_m(const Sample& s) { return s.sin_m[M]; }

// Values from inputs.
double first(const double* in, double) { return in[0]; }
double half_trace(const double* in, double) { return 0.5 * (in[0] + in[1]); }
// Stress: inputs p_xx, p_xy, p_yy, p_yx (the first three set the block size, as they always
// did: the tensor is symmetric to round-off).
template <double StressDerived::*F> double stress(const double* in, double rate) {
  const double pt[4] = {in[0], in[1], in[3], in[2]};
  return derive_stress(pt, rate).*F;
}
double S2(const double* in, double) { return nematic_S2(in[0], in[1]); }
double theta2(const double* in, double) { return nematic_theta2_deg(in[0], in[1]); }
double ratio(const double* in, double) { return in[0] / in[1]; }
double one_minus(const double* in, double) { return 1.0 - in[0]; }
// Contact types with side-side at double weight (Fig. 18); all contacts, rattlers included.
template <int K> double type_fraction(const double* in, double) {
  const double w[3] = {in[0], in[1], 2.0 * in[2]};
  return w[K] / (w[0] + w[1] + w[2]);
}
double order(const double* in, double) { return contact_order(in[0], in[1], in[2]); }
template <int M> double direction(const double* in, double) {
  return contact_direction_deg(in[0], in[1], M);
}

const std::vector<Get> kStress = {p_tot<0>, p_tot<1>, p_tot<3>, p_tot<2>};

ObservableRow stress_row(const char* name, double (*v)(const double*, double)) {
  return {name, true, E::Function, kStress, v, 3};
}

} // namespace

const std::vector<ObservableRow>& observable_table() {
  static const std::vector<ObservableRow> t = {
      {"strain", true, E::None, {strain}, first},
      {"p_el_xx", true, E::None, {p_el<0>}, first},
      {"p_el_xy", true, E::None, {p_el<1>}, first},
      {"p_el_yx", true, E::None, {p_el<2>}, first},
      {"p_el_yy", true, E::None, {p_el<3>}, first},
      {"p_dis_xx", true, E::None, {p_dis<0>}, first},
      {"p_dis_xy", true, E::None, {p_dis<1>}, first},
      {"p_dis_yx", true, E::None, {p_dis<2>}, first},
      {"p_dis_yy", true, E::None, {p_dis<3>}, first},
      {"p_xx", true, E::None, {p_tot<0>}, first},
      {"p_xy", true, E::None, {p_tot<1>}, first},
      {"p_yx", true, E::None, {p_tot<2>}, first},
      {"p_yy", true, E::None, {p_tot<3>}, first},
      stress_row("p", stress<&StressDerived::p>),
      stress_row("sigma", stress<&StressDerived::sigma>),
      stress_row("sigma_xy", stress<&StressDerived::sigma_xy>),
      stress_row("N1", stress<&StressDerived::N1>),
      stress_row("theta_minus_deg", stress<&StressDerived::theta_minus_deg>),
      stress_row("eta", stress<&StressDerived::eta>),
      stress_row("eta_p", stress<&StressDerived::eta_p>),
      stress_row("mu", stress<&StressDerived::mu>),
      stress_row("J", stress<&StressDerived::J>),
      {"energy", true, E::Mean, {energy}, first},
      {"Z", true, E::Mean, {Z}, first},
      {"Z_tip_tip", true, E::None, {contacts<0>}, first},
      {"Z_tip_side", true, E::None, {contacts<1>}, first},
      {"Z_side_side", true, E::None, {contacts<2>}, first},
      {"S2", true, E::Mean, {nem_c, nem_s}, S2},
      {"theta2_deg", true, E::Function, {nem_c, nem_s}, theta2},
      {"rotation_rate", true, E::Mean, {rotation}, first},
      {"Z_no_rattlers", true, E::Function, {z_nr, nonrattlers}, ratio},
      {"rattler_fraction", true, E::Function, {nonrattlers}, one_minus},
      {"Z_side_once", true, E::Function, {z_nr_once, nonrattlers}, ratio},
      {"P_side", true, E::Function, {ends_flat, ends}, ratio},
      {"C2", true, E::Function, {cos_m<0>, sin_m<0>, ends}, order},
      {"C4", true, E::Function, {cos_m<1>, sin_m<1>, ends}, order},
      {"C6", true, E::Function, {cos_m<2>, sin_m<2>, ends}, order},
      {"theta_c2_deg", true, E::Angle, {cos_m<0>, sin_m<0>}, direction<2>, 0, 180.0},
      {"theta_c4_deg", true, E::Angle, {cos_m<1>, sin_m<1>}, direction<4>, 0, 90.0},
      {"theta_c6_deg", true, E::Angle, {cos_m<2>, sin_m<2>}, direction<6>, 0, 60.0},
      // summary only
      {"p_el", false, E::Mean, {p_el<0>, p_el<3>}, half_trace},
      {"p_dis", false, E::Mean, {p_dis<0>, p_dis<3>}, half_trace},
      {"frac_tip_tip", false, E::Function, {contacts<0>, contacts<1>, contacts<2>},
       type_fraction<0>},
      {"frac_tip_side", false, E::Function, {contacts<0>, contacts<1>, contacts<2>},
       type_fraction<1>},
      {"frac_side_side", false, E::Function, {contacts<0>, contacts<1>, contacts<2>},
       type_fraction<2>},
  };
  return t;
}

double observable_value(const ObservableRow& row, const Sample& s, double rate) {
  double in[8];
  for (std::size_t k = 0; k < row.inputs.size(); ++k) in[k] = row.inputs[k](s);
  return row.value(in, rate);
}

} // namespace shearjam
