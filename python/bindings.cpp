// Python bindings: concur._concur, wrapped by the concur package (python/concur).
#include <concur/version.hpp>
#include <concur/certificate.hpp>
#include <concur/critical_friction.hpp>
#include <concur/draw.hpp>
#include <concur/io.hpp>
#include <concur/judge.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <cmath>
#include <thread>
#include <vector>
#include <string>

namespace py = pybind11;

namespace {

/// An exact rational from a Python number: float (its exact binary value),
/// int, fractions.Fraction (anything with numerator/denominator) or str.
/// The decimal text of a Python int, after checking its size: Python 3.11
/// refuses str() of ints over 4300 digits with a message naming no field, and
/// concur refuses numbers over max_number_bits anyway.
std::string int_text(const py::handle& v, const std::string& field) {
  const std::size_t bits = v.attr("bit_length")().cast<std::size_t>();
  if (bits > concur::max_number_bits)
    throw std::invalid_argument(field + ": a number of " + std::to_string(bits) +
                                " bits, beyond concur's limit of " + std::to_string(concur::max_number_bits) +
                                " bits per number");
  return py::str(v).cast<std::string>();
}

/// An exact rational from a Python number: float (its exact binary value),
/// int, fractions.Fraction (anything with numerator/denominator), str, or a
/// numpy scalar (integer, or floating of any width, taken exactly).  Anything
/// else (bool, complex, bytes, arrays that are not 0-dimensional) is refused.
concur::rational to_rational(const py::handle& v, const std::string& field) {
  if (py::isinstance<py::bool_>(v))
    throw std::invalid_argument(field + ": expected a number, got a bool");
  if (py::isinstance<py::int_>(v)) return concur::parse_rational(int_text(v, field), field);
  if (py::isinstance<py::float_>(v)) return concur::exact_value(v.cast<double>(), field);
  if (py::isinstance<py::str>(v)) return concur::parse_rational(v.cast<std::string>(), field);
  if (py::hasattr(v, "dtype") && py::hasattr(v, "ndim")) {  // numpy scalars and 0-d arrays
    if (v.attr("ndim").cast<int>() != 0)
      throw std::invalid_argument(field + ": expected a number, got an array of shape " +
                                  py::str(v.attr("shape")).cast<std::string>());
    const std::string kind = py::str(v.attr("dtype").attr("kind")).cast<std::string>();
    if (kind == "i" || kind == "u") return concur::parse_rational(int_text(v.attr("item")(), field), field);
    if (kind == "f") {
      const py::object x = v.attr("item")();  // a Python float, exact up to float64
      if (v.attr("dtype").attr("itemsize").cast<int>() <= 8) return concur::exact_value(x.cast<double>(), field);
      // Wider than binary64 (longdouble): its exact ratio, never rounded.
      const py::object as_float = py::module_::import("numpy").attr("isfinite")(v);
      if (!as_float.cast<bool>())
        throw std::invalid_argument(field + ": value must be finite, got " + py::repr(v).cast<std::string>());
      const py::tuple ratio = v.attr("as_integer_ratio")();
      return concur::parse_rational(int_text(ratio[0], field) + "/" + int_text(ratio[1], field), field);
    }
    throw std::invalid_argument(field + ": expected a real number, got " + py::repr(v).cast<std::string>());
  }
  if (py::hasattr(v, "numerator") && py::hasattr(v, "denominator") && !PyComplex_Check(v.ptr())) {
    return concur::parse_rational(int_text(v.attr("numerator"), field) + "/" + int_text(v.attr("denominator"), field),
                                  field);
  }
  throw std::invalid_argument(field + ": expected a number, got " + py::repr(v).cast<std::string>());
}

concur::vector_3 to_vector(const py::handle& v, const std::string& field) {
  const bool text = py::isinstance<py::str>(v) || py::isinstance<py::bytes>(v) || PyByteArray_Check(v.ptr());
  if (text || !py::isinstance<py::sequence>(v) || py::len(v) != 3)
    throw std::invalid_argument(field + ": expected 3 numbers, got " + py::repr(v).cast<std::string>());
  const py::sequence s = py::reinterpret_borrow<py::sequence>(v);
  return {to_rational(s[0], field + "[0]"), to_rational(s[1], field + "[1]"), to_rational(s[2], field + "[2]")};
}

const py::handle member(const py::dict& d, const char* key, const std::string& field) {
  if (!d.contains(key)) throw std::invalid_argument((field.empty() ? "" : field + ".") + key + ": missing");
  return d[key];
}

concur::grasp to_grasp(const py::dict& d) {
  const concur::rational mu = to_rational(member(d, "mu", ""), "mu");
  const py::handle cs = member(d, "contacts", "");
  if (!py::isinstance<py::sequence>(cs) || py::len(cs) != 3)
    throw std::invalid_argument("contacts: expected 3 contacts, got " + py::repr(cs).cast<std::string>());
  std::array<concur::contact, 3> contacts;
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(cs);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string at = "contacts[" + std::to_string(i) + "]";
    if (!py::isinstance<py::dict>(seq[i])) throw std::invalid_argument(at + ": expected a dict");
    const py::dict c = seq[i].cast<py::dict>();
    contacts[i].position = to_vector(member(c, "position", at), at + ".position");
    contacts[i].inward_normal = to_vector(member(c, "normal", at), at + ".normal");
    if (c.contains("mu")) contacts[i].friction_coefficient = to_rational(c["mu"], at + ".mu");
    if (c.contains("edges")) {  // the pyramid model (docs/pyramids.md)
      const py::handle es = c["edges"];
      const std::string field = at + ".edges";
      const bool text = py::isinstance<py::str>(es) || py::isinstance<py::bytes>(es);
      if (text || !py::isinstance<py::sequence>(es))
        throw std::invalid_argument(field + ": expected a sequence of [x, y, z] edge directions, got " +
                                    py::repr(es).cast<std::string>().substr(0, 80));
      const py::sequence eseq = py::reinterpret_borrow<py::sequence>(es);
      const std::size_t m = static_cast<std::size_t>(py::len(eseq));
      if (m < 3 || m > concur::max_pyramid_edges)  // before any is read
        throw std::invalid_argument(field + ": a pyramid needs 3 to " + std::to_string(concur::max_pyramid_edges) +
                                    " edges, got " + std::to_string(m));
      for (std::size_t j = 0; j < m; ++j)
        contacts[i].edges.push_back(to_vector(eseq[j], field + "[" + std::to_string(j) + "]"));
    }
  }
  return concur::grasp(std::move(contacts), mu);
}

int kind_code(concur::polygon_kind k) { return static_cast<int>(k); }

using double_array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// The batch calls' shared check: positions and normals (N, 3, 3); returns N.
py::ssize_t grasp_count(const double_array& positions, const double_array& normals) {
  if (positions.ndim() != 3 || positions.shape(1) != 3 || positions.shape(2) != 3)
    throw std::invalid_argument("positions: expected shape (N, 3, 3)");
  const py::ssize_t n = positions.shape(0);
  if (normals.ndim() != 3 || normals.shape(0) != n || normals.shape(1) != 3 || normals.shape(2) != 3)
    throw std::invalid_argument("normals: expected shape (N, 3, 3) with the positions' N");
  return n;
}

/// Runs row(r) for every r in [0, n) on `threads` threads, the caller's
/// among them; the caller takes the GIL back between its rows, so that
/// Ctrl-C arrives (KeyboardInterrupt) after at most one row per thread.
/// row() must not touch Python objects.
template <class Row>
void for_rows(py::ssize_t n, unsigned threads, Row&& row) {
  if (threads < 1 || threads > 256) throw std::invalid_argument("threads: expected 1 to 256");
  std::atomic<py::ssize_t> next{0};
  std::atomic<bool> stop{false};
  std::vector<std::thread> pool;
  auto join = [&] {
    py::gil_scoped_release release;
    for (std::thread& t : pool) t.join();
  };
  for (unsigned k = 1; k < threads; ++k)
    pool.emplace_back([&] {
      for (py::ssize_t r; !stop && (r = next++) < n;) row(r);
    });
  // The caller's thread takes rows without the GIL and takes it back to look
  // for Ctrl-C every 20 ms (not every row: that cost ~40% on fast rows).
  for (bool more = true; more;) {
    {
      py::gil_scoped_release release;
      const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
      py::ssize_t r = 0;
      while ((more = (r = next++) < n)) {
        row(r);
        if (std::chrono::steady_clock::now() >= until) break;
      }
    }
    if (PyErr_CheckSignals() != 0) {
      stop = true;
      join();
      throw py::error_already_set();
    }
  }
  join();
}

/// Row messages (empty: judged) as the Python list of str or None.
py::list messages(const std::vector<std::string>& errors) {
  py::list out;
  for (const std::string& e : errors) {
    if (e.empty()) out.append(py::none());
    else out.append(e);
  }
  return out;
}

py::dict judge_batch(py::array_t<double, py::array::c_style | py::array::forcecast> positions,
                     py::array_t<double, py::array::c_style | py::array::forcecast> normals,
                     py::array_t<double, py::array::c_style | py::array::forcecast> mu, bool fast, unsigned threads,
                     bool critical, bool certificate) {
  const py::ssize_t n = grasp_count(positions, normals);
  const bool per_contact = mu.ndim() == 2;
  if (!(mu.ndim() == 0 || (mu.ndim() == 1 && mu.shape(0) == n) || (per_contact && mu.shape(0) == n && mu.shape(1) == 3)))
    throw std::invalid_argument("mu: expected shape (), (N,) or (N, 3)");
  py::array_t<bool> sector_exists({n, py::ssize_t(3)}), sector_tangent({n, py::ssize_t(3)}), criterion(n), exists(n),
      bounded(n), force_closure(n), ok(n);
  py::array_t<std::int8_t> kind(n), equilibrium_kind(n), failed_step(n), tie_criterion(n), tie_polygon(n),
      tie_force_closure(n);
  py::array_t<double> area(n), forces({n, py::ssize_t(3), py::ssize_t(3)}), critical_mu(critical ? n : 0);
  auto cm = critical_mu.mutable_unchecked<1>();
  std::vector<std::string> errors(static_cast<std::size_t>(n)), certificates(certificate ? errors.size() : 0);
  auto tc = tie_criterion.mutable_unchecked<1>();
  auto tp = tie_polygon.mutable_unchecked<1>();
  auto tf = tie_force_closure.mutable_unchecked<1>();
  auto ar = area.mutable_unchecked<1>();
  auto fo = forces.mutable_unchecked<3>();
  const double* m = mu.data();
  auto se = sector_exists.mutable_unchecked<2>();
  auto st = sector_tangent.mutable_unchecked<2>();
  auto cr = criterion.mutable_unchecked<1>();
  auto ex = exists.mutable_unchecked<1>();
  auto bd = bounded.mutable_unchecked<1>();
  auto fc = force_closure.mutable_unchecked<1>();
  auto okv = ok.mutable_unchecked<1>();
  auto kd = kind.mutable_unchecked<1>();
  auto ek = equilibrium_kind.mutable_unchecked<1>();
  auto fs = failed_step.mutable_unchecked<1>();
  const double* P = positions.data();
  const double* N = normals.data();
  const int mu_dims = mu.ndim();
  for_rows(n, threads, [&](py::ssize_t r) {
    const double* pos = P + 9 * r;  // C-contiguous (N, 3, 3): contact stride 3
    const double* nor = N + 9 * r;
    for (int i = 0; i < 3; ++i) se(r, i) = st(r, i) = false;
    cr(r) = ex(r) = bd(r) = fc(r) = okv(r) = false;
    kd(r) = ek(r) = tc(r) = tp(r) = tf(r) = -1;
    fs(r) = 0;
    ar(r) = std::nan("");
    if (critical) cm(r) = std::nan("");
    for (int i = 0; i < 3; ++i)
      for (int d = 0; d < 3; ++d) fo(r, i, d) = std::nan("");
    try {
      const concur::grasp g = per_contact ? concur::make_grasp_strided(pos, nor, 3, 1, m[3 * r], m + 3 * r)
                                          : concur::make_grasp_strided(pos, nor, 3, 1, mu_dims == 0 ? m[0] : m[r]);
      const concur::judge_result j = concur::judge(g, concur::judge_settings{!fast});
      for (int i = 0; i < 3; ++i) {
        se(r, i) = j.sectors[i].exists;
        st(r, i) = j.sectors[i].tangent;
      }
      cr(r) = j.criterion.verdict;
      fs(r) = static_cast<std::int8_t>(j.criterion.failed_step.value_or(0));
      ex(r) = j.exists();
      kd(r) = static_cast<std::int8_t>(kind_code(j.polygons.concurrent.kind));
      bd(r) = j.polygons.concurrent.bounded;
      ek(r) = static_cast<std::int8_t>(kind_code(j.polygons.equilibrium.kind));
      fc(r) = j.forces.force_closure;
      tc(r) = static_cast<std::int8_t>(j.ties.criterion);
      tp(r) = static_cast<std::int8_t>(j.ties.polygon);
      tf(r) = static_cast<std::int8_t>(j.ties.force_closure);
      if (j.polygons.concurrent.area) ar(r) = *j.polygons.concurrent.area;
      if (j.forces.witness)
        for (int i = 0; i < 3; ++i)
          for (int d = 0; d < 3; ++d) fo(r, i, d) = j.forces.witness->forces[i][d];
      if (critical) {  // mu* alone (no mu_T*), correctly rounded
        concur::critical_options o;
        o.polygon = false;
        cm(r) = concur::critical_mu(g, o).force_closure.approx;
      }
      if (certificate)
        certificates[static_cast<std::size_t>(r)] = concur::certificate_json(concur::certify_force_closure(g, j));
      okv(r) = true;
    } catch (const std::exception& e) {
      errors[static_cast<std::size_t>(r)] = std::string("row ") + std::to_string(r) + ": " + e.what();
    }
  });
  py::dict out;
  out["ok"] = ok;
  out["error"] = messages(errors);
  out["sector_exists"] = sector_exists;
  out["sector_tangent"] = sector_tangent;
  out["criterion"] = criterion;
  out["failed_step"] = failed_step;
  out["exists"] = exists;
  out["polygon_kind"] = kind;
  out["polygon_bounded"] = bounded;
  out["equilibrium_kind"] = equilibrium_kind;
  out["force_closure"] = force_closure;
  out["tie_criterion"] = tie_criterion;
  out["tie_polygon"] = tie_polygon;
  out["tie_force_closure"] = tie_force_closure;
  out["area"] = area;
  out["forces"] = forces;
  if (critical) out["critical_mu"] = critical_mu;
  if (certificate) out["certificate"] = messages(certificates);  // JSON texts, None for an error row
  return out;
}

/// mu* and mu_T* (approximations, correctly rounded; inf when never) of N
/// grasps, their margins, whether mu* is rational, and P(mu > mu*) over
/// `samples` when given (decided exactly).
py::dict critical_mu_batch(py::array_t<double, py::array::c_style | py::array::forcecast> positions,
                           py::array_t<double, py::array::c_style | py::array::forcecast> normals,
                           py::array_t<double, py::array::c_style | py::array::forcecast> mu,
                           std::optional<py::array_t<double, py::array::c_style | py::array::forcecast>> samples,
                           unsigned threads) {
  const py::ssize_t n = grasp_count(positions, normals);
  const bool per_contact = mu.ndim() == 2;
  if (!(mu.ndim() == 1 && mu.shape(0) == n) && !(per_contact && mu.shape(0) == n && mu.shape(1) == 3))
    throw std::invalid_argument("mu: expected shape (N,) or (N, 3)");
  std::vector<double> sample_values;
  if (samples) {
    if (samples->ndim() != 1 || samples->shape(0) == 0) throw std::invalid_argument("samples: expected shape (M,), M > 0");
    sample_values.assign(samples->data(), samples->data() + samples->shape(0));
  }
  py::array_t<double> mu_star(n), mu_t_star(n), margin(n), p_samples(n);
  py::array_t<bool> ok(n), rational(n);
  std::vector<std::string> errors(static_cast<std::size_t>(n));
  const double* m = mu.data();
  auto fs = mu_star.mutable_unchecked<1>();
  auto ts = mu_t_star.mutable_unchecked<1>();
  auto mg = margin.mutable_unchecked<1>();
  auto ps = p_samples.mutable_unchecked<1>();
  auto okv = ok.mutable_unchecked<1>();
  auto ra = rational.mutable_unchecked<1>();
  const double nan = std::nan("");
  const double* P = positions.data();
  const double* N = normals.data();
  for_rows(n, threads, [&](py::ssize_t r) {
    const double* pos = P + 9 * r;  // C-contiguous (N, 3, 3): contact stride 3
    const double* nor = N + 9 * r;
    fs(r) = ts(r) = mg(r) = ps(r) = nan;
    okv(r) = ra(r) = false;
    try {
      const concur::grasp g = per_contact ? concur::make_grasp_strided(pos, nor, 3, 1, 1.0, m + 3 * r)
                                          : concur::make_grasp_strided(pos, nor, 3, 1, m[r]);
      const concur::critical_friction c = concur::critical_mu(g);
      fs(r) = c.force_closure.approx;
      ts(r) = c.polygon.approx;
      mg(r) = concur::friction_margin(g, c);
      ra(r) = c.force_closure.mu.has_value();
      if (!sample_values.empty()) ps(r) = concur::probability_samples(c.force_closure, sample_values);
      okv(r) = true;
    } catch (const std::exception& e) {
      errors[static_cast<std::size_t>(r)] = std::string("row ") + std::to_string(r) + ": " + e.what();
    }
  });
  py::dict out;
  out["ok"] = ok;
  out["error"] = messages(errors);
  out["force_closure"] = mu_star;
  out["polygon"] = mu_t_star;
  out["margin"] = margin;
  out["rational"] = rational;
  if (samples) out["p_samples"] = p_samples;
  return out;
}

/// FNV-1a, 64 bits, of an id's text; 0 means "no id" (an id hashing to 0
/// is given 1).  The caller compares the texts of equal hashes.
std::uint64_t id_hash(const std::string& id) {
  if (id.empty()) return 0;
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : id) h = (h ^ c) * 1099511628211ull;
  return h == 0 ? 1 : h;
}

/// A read-only streambuf over memory (no copy).
struct memory_buffer : std::streambuf {
  memory_buffer(char* begin, char* end) { setg(begin, begin, end); }
};

/// concur::judge_block over bytes [start, end) of the file `input`, written
/// to the file `output`: (lines, error lines, each line's id hash as uint64),
/// all of it without the GIL.
py::tuple judge_file_range(const std::string& input, std::uint64_t start, std::uint64_t end, const std::string& output,
                           bool as_double, bool outward_normals, bool fast, unsigned threads) {
  if (end < start) throw std::invalid_argument("end: before start");
  if (threads < 1 || threads > 256) throw std::invalid_argument("threads: expected 1 to 256");
  concur::judge_options options;
  options.read = concur::read_options{as_double, outward_normals};
  options.settings.boolean_polygon = !fast;
  options.threads = threads;
  std::vector<std::string> ids;
  std::size_t failed = 0;
  {
    py::gil_scoped_release release;
    std::ifstream in(input, std::ios::binary);
    if (!in) throw std::invalid_argument("input: cannot open " + input);
    std::string data(static_cast<std::size_t>(end - start), '\0');
    in.seekg(static_cast<std::streamoff>(start));
    if (!in.read(data.data(), static_cast<std::streamsize>(data.size())))
      throw std::runtime_error("input: cannot read bytes " + std::to_string(start) + " to " + std::to_string(end) +
                               " of " + input);
    memory_buffer buffer(data.data(), data.data() + data.size());
    std::istream text(&buffer);
    std::ofstream out(output, std::ios::binary | std::ios::trunc);
    if (!out) throw std::invalid_argument("output: cannot write " + output);
    failed = concur::judge_block(text, out, options, ids);
    out.close();
    if (!out) throw std::runtime_error("output: writing " + output + " failed");
  }
  py::array_t<std::uint64_t> hashes(static_cast<py::ssize_t>(ids.size()));
  auto h = hashes.mutable_unchecked<1>();
  for (std::size_t j = 0; j < ids.size(); ++j) h(static_cast<py::ssize_t>(j)) = id_hash(ids[j]);
  return py::make_tuple(ids.size(), failed, hashes);
}

}  // namespace

PYBIND11_MODULE(_concur, m) {
  m.doc() = "concur: exact judgments of three-finger frictional grasps (C++ core).";
  m.attr("__version__") = concur::version;
  m.def(
      "judge_json",
      [](const py::dict& grasp, bool outward_normals, bool certificate) {
        const concur::grasp given = to_grasp(grasp);
        py::gil_scoped_release release;
        const concur::grasp g = outward_normals ? concur::with_normals_reversed(given) : given;
        const concur::judge_result r = concur::judge(g);
        std::string text = concur::judgment_json(r);
        if (certificate) {
          text.pop_back();  // the closing brace
          text += ",\"certificate\":" + concur::certificate_json(concur::certify_force_closure(g, r)) + "}";
        }
        return text;
      },
      py::arg("grasp"), py::arg("outward_normals") = false, py::arg("certificate") = false,
      "The contract's JSON object (without the id) for one grasp dict.");
  m.def(
      "judge_line",
      [](const std::string& line, bool as_double, bool outward_normals) {
        bool failed = false;
        py::gil_scoped_release release;
        return concur::judge_line(line, concur::read_options{as_double, outward_normals}, failed);
      },
      py::arg("line"), py::arg("as_double") = false, py::arg("outward_normals") = false,
      "Judges one JSON Lines record exactly as `concur judge` does; returns the output line.");
  m.def(
      "draw_svg",
      [](const py::dict& grasp, const std::string& name, bool outward_normals) {
        const concur::grasp given = to_grasp(grasp);
        py::gil_scoped_release release;
        return concur::draw(outward_normals ? concur::with_normals_reversed(given) : given, {name, {}}).svg;
      },
      py::arg("grasp"), py::arg("name") = "", py::arg("outward_normals") = false, "The SVG picture of one grasp dict (concur draw).");
  // One grasp dict in, one JSON text out (the critical coefficient, the profile).
  auto critical_text = [](std::string (*write)(const concur::grasp&, int)) {
    return [write](const py::dict& grasp, bool outward_normals, int digits) {
      if (digits < 1 || digits > 1000) throw std::invalid_argument("digits: expected 1 to 1000");
      const concur::grasp given = to_grasp(grasp);
      py::gil_scoped_release release;
      return write(outward_normals ? concur::with_normals_reversed(given) : given, digits);
    };
  };
  m.def("critical_mu_json", critical_text(&concur::critical_mu_json), py::arg("grasp"),
        py::arg("outward_normals") = false, py::arg("digits") = 17,
        "The critical_mu object (docs/cli.md) of one grasp dict, as JSON.");
  m.def("profile_json", critical_text(&concur::profile_json), py::arg("grasp"), py::arg("outward_normals") = false,
        py::arg("digits") = 17, "The friction profile (docs/cli.md, concur profile) of one grasp dict, as JSON.");
  m.def("critical_mu_batch", &critical_mu_batch, py::arg("positions"), py::arg("normals"), py::arg("mu"),
        py::arg("samples") = py::none(), py::arg("threads") = 1u,
        "mu* of N grasps given as float64 arrays; see concur.critical_mu_batch.");
  m.def("judge_batch", &judge_batch, py::arg("positions"), py::arg("normals"), py::arg("mu"), py::arg("fast") = false,
        py::arg("threads") = 1u, py::arg("critical") = false, py::arg("certificate") = false,
        "Judges N grasps given as float64 arrays; see concur.judge_batch.");
  m.def("judge_file_range", &judge_file_range, py::arg("input"), py::arg("start"), py::arg("end"), py::arg("output"),
        py::arg("as_double") = false, py::arg("outward_normals") = false, py::arg("fast") = false,
        py::arg("threads") = 1u, "Judges bytes [start, end) of a JSON Lines file; see concur.judge_file_range.");
}
