// CGAL's Algebraic_kernel_d_1 against FLINT/Arb on the concurrency
// polynomials of the critical friction coefficient (docs/performance.md,
// "The critical friction coefficient").  Not built by CMake: Arb is not a
// dependency of concur.  The recipe (Debian 12):
//
//   apt-get install -y libflint-arb-dev libflint-dev
//   g++ -std=c++17 -O2 -Iinclude -Ibuild/include -Isrc bench/extra/roots_cgal_vs_arb.cpp \
//       -o /tmp/roots build/libconcur.a -lflint-arb -lflint -lgmpxx -lgmp -lmpfr -lpthread
//   build/concur generate --kind random --count 400 --seed 21 --as-double > /tmp/random.jsonl
//   /tmp/roots /tmp/random.jsonl
//
// It collects the squarefree polynomials of the grasps whose mu* is a root of
// degree >= 4, isolates their real roots with both libraries and prints the
// median times and whether the numbers of real roots agree.
#include "concur/critical_friction.hpp"
#include "concur/io.hpp"
#include "exact/roots.hpp"
#include <arb_fmpz_poly.h>
#include <flint/fmpz_poly.h>
#include <acb.h>
#include <chrono>
#include <fstream>
#include <iostream>
#include <algorithm>
using namespace concur;
int main(int argc, char** argv) {
  std::ifstream in(argv[1]); std::string line; std::vector<detail::int_polynomial> polys;
  while (std::getline(in, line)) {
    auto c = critical_mu(parse_grasp(line, {true}), {false});
    if (!c.force_closure.infinite && c.force_closure.polynomial.size() >= 5) polys.push_back(c.force_closure.polynomial);
  }
  size_t bits = 0; for (auto& p : polys) for (auto& z : p) bits = std::max(bits, mpz_sizeinbase(z.get_mpz_t(), 2));
  std::cout << polys.size() << " polynomials, max coefficient bits " << bits << "\n";
  std::vector<double> tc, ta; int agree = 0;
  for (auto& p : polys) {
    auto t0 = std::chrono::steady_clock::now();
    auto roots = detail::real_roots({p}, mpq_class(-1000000));
    auto t1 = std::chrono::steady_clock::now();
    fmpz_poly_t f; fmpz_poly_init(f);
    for (size_t k = 0; k < p.size(); ++k) { fmpz_t z; fmpz_init(z); fmpz_set_mpz(z, p[k].get_mpz_t()); fmpz_poly_set_coeff_fmpz(f, k, z); fmpz_clear(z); }
    const slong d = fmpz_poly_degree(f);
    auto t2 = std::chrono::steady_clock::now();
    acb_ptr r = _acb_vec_init(d);
    arb_fmpz_poly_complex_roots(r, f, 0, 64);
    int real = 0; for (slong k = 0; k < d; ++k) if (arb_is_zero(acb_imagref(r + k))) ++real;
    auto t3 = std::chrono::steady_clock::now();
    _acb_vec_clear(r, d); fmpz_poly_clear(f);
    tc.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    ta.push_back(std::chrono::duration<double, std::micro>(t3 - t2).count());
    if (real == (int)roots.size()) ++agree;
  }
  std::sort(tc.begin(), tc.end()); std::sort(ta.begin(), ta.end());
  std::cout << "CGAL Algebraic_kernel_d_1 (CORE BigInt) median " << tc[tc.size()/2] << " us, max " << tc.back() << "\n";
  std::cout << "Arb arb_fmpz_poly_complex_roots median " << ta[ta.size()/2] << " us, max " << ta.back() << "\n";
  std::cout << "same number of real roots: " << agree << "/" << polys.size() << "\n";
}
