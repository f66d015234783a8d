#include "shearjam/timeseries.hpp"

#include "shearjam/observable_table.hpp"

#include <hdf5.h>
#include <stdexcept>

#include "shearjam/atomic_file.hpp"

namespace shearjam {
namespace {

// RAII for HDF5 identifiers.
struct H5Id {
  hid_t id;
  herr_t (*close)(hid_t);
  H5Id(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {
    if (id < 0) throw std::runtime_error("HDF5 call failed");
  }
  ~H5Id() { close(id); }
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
};

void check(herr_t e) {
  if (e < 0) throw std::runtime_error("HDF5 write failed");
}

void write_1d(hid_t file, const std::string& name, const double* data, hsize_t n) {
  H5Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  // No modification times in the object headers: the same samples give the same bytes, so a
  // resumed run's file is identical to an uninterrupted one's.
  H5Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  check(H5Pset_obj_track_times(dcpl.id, false));
  H5Id ds(
      H5Dcreate2(file, name.c_str(), H5T_IEEE_F64LE, space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT),
      H5Dclose);
  if (n) check(H5Dwrite(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data));
}

void write_attr(hid_t obj, const char* name, double v) {
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Id at(H5Acreate2(obj, name, H5T_IEEE_F64LE, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  check(H5Awrite(at.id, H5T_NATIVE_DOUBLE, &v));
}

void write_angles(hid_t file, const AngleHistogram& angles, const AngleBins& bins) {
  const auto r = angles.result(bins);
  H5Id g(H5Gcreate2(file, "contact_angle", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  const auto te = bins.theta_edges();
  write_1d(g.id, "theta_edges", te.data(), te.size());
  write_1d(g.id, "u_edges", bins.u_edges().data(), bins.u_edges().size());
  const char* sp[3] = {"_small", "_big", ""};
  for (int k = 0; k < 3; ++k) {
    const hsize_t nb = bins.size();
    write_1d(g.id, std::string("P") + sp[k], r.P[k].data(), nb);
    write_1d(g.id, std::string("P_err") + sp[k], r.P_err[k].data(), nb);
    write_1d(g.id, std::string("R") + sp[k], r.R[k].data(), nb);
    write_1d(g.id, std::string("R_err") + sp[k], r.R_err[k].data(), nb);
    write_1d(g.id, std::string("F") + sp[k], r.F[k].data(), nb);
  }
  write_attr(g.id, "samples", static_cast<double>(angles.samples()));
}

// HDF5's automatic error printing off, once: failures become exceptions with one line.
struct QuietHdf5 {
  QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};

} // namespace

const std::vector<std::string>& timeseries_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const ObservableRow& row : observable_table())
      if (row.series) v.emplace_back(row.name);
    return v;
  }();
  return names;
}

std::vector<double> timeseries_row(const Sample& s, double rate) {
  std::vector<double> v;
  v.reserve(timeseries_names().size());
  for (const ObservableRow& row : observable_table())
    if (row.series) v.push_back(observable_value(row, s, rate));
  return v;
}

void write_timeseries(const std::string& path, const std::vector<Sample>& samples, double rate,
                      const AngleHistogram* angles, const AngleBins* bins) {
  static const QuietHdf5 quiet;
  const auto& names = timeseries_names();
  std::vector<std::vector<double>> cols(names.size(), std::vector<double>(samples.size()));
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto row = timeseries_row(samples[i], rate);
    for (std::size_t k = 0; k < names.size(); ++k) cols[k][i] = row[k];
  }
  // The file is built in memory (HDF5's core driver, no backing store) and its image written
  // with write_file_atomic: HDF5 never touches the disk, so a full disk or a quota gives one
  // clean "cannot write PATH: No space left on device" and leaves the previous file in place
  // (HDF5 writing the file itself printed its error stack, renamed a corrupt file into place
  // and crashed at exit).
  std::string image;
  {
    H5Id fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
    check(H5Pset_obj_track_times(fcpl.id, false));
    H5Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    check(H5Pset_fapl_core(fapl.id, 1 << 20, false));
    H5Id file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id, fapl.id), H5Fclose);
    for (std::size_t k = 0; k < names.size(); ++k)
      write_1d(file.id, names[k], cols[k].data(), samples.size());
    write_attr(file.id, "rate", rate);
    if (angles && bins) write_angles(file.id, *angles, *bins);
    check(H5Fflush(file.id, H5F_SCOPE_GLOBAL));
    const ssize_t n = H5Fget_file_image(file.id, nullptr, 0);
    if (n <= 0) throw std::runtime_error("HDF5: cannot take the time-series file image");
    image.resize(static_cast<std::size_t>(n));
    if (H5Fget_file_image(file.id, image.data(), image.size()) != n)
      throw std::runtime_error("HDF5: cannot take the time-series file image");
  }
  write_file_atomic(path, image);
}

} // namespace shearjam
