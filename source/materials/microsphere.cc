#include <deal.II/base/point.h>

#include <thrombosim/base/exceptions.h>
#include <thrombosim/materials/microsphere.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

namespace thrombosim::materials
{
  void
  SphereRule::compute_structure_tensors()
  {
    M.resize(directions.size());
    MM.resize(directions.size());
    for (unsigned int b = 0; b < directions.size(); ++b)
      {
        const dealii::Tensor<1, 3> &N = directions[b];
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = i; j < 3; ++j)
            M[b][i][j] = N[i] * N[j];
        MM[b] = dealii::outer_product(M[b], M[b]);
      }
  }



  namespace
  {
    using Point3 = std::array<double, 3>;

    /** The representative of {p, -p}: the one whose last non-zero coordinate is positive. */
    Point3
    canonical_representative(const Point3 &p)
    {
      for (int d = 2; d >= 0; --d)
        if (p[d] != 0.)
          {
            if (p[d] > 0.)
              return p;
            return Point3{{-p[0], -p[1], -p[2]}};
          }
      return p;
    }

    /**
     * All distinct images of @p generator under coordinate permutations and sign changes,
     * reduced to one representative per antipodal pair. Sign changes and permutations do not
     * round, so exact comparison identifies duplicates.
     */
    std::vector<Point3>
    half_orbit(const Point3 &generator)
    {
      std::vector<Point3> points;
      std::array<int, 3>  perm{{0, 1, 2}};
      do
        {
          for (unsigned int signs = 0; signs < 8; ++signs)
            {
              Point3 p;
              for (unsigned int d = 0; d < 3; ++d)
                {
                  const double x = generator[perm[d]];
                  p[d]           = ((signs >> d) & 1U) ? -x : x;
                  if (p[d] == 0.)
                    p[d] = 0.; // no negative zeros
                }
              points.push_back(canonical_representative(p));
            }
      } while (std::next_permutation(perm.begin(), perm.end()));
      std::sort(points.begin(), points.end());
      points.erase(std::unique(points.begin(), points.end()), points.end());
      return points;
    }
  } // namespace



  SphereRule
  make_heo_xu_45_rule()
  {
    // Orbit generators and the weight of one of the 90 points (Heo & Xu 2001, MODEL.md).
    const double a1 = 0.337785899794254704343;
    const double a2 = 0.658511676782127178561;
    const double q  = 0.399194381765116773675;
    const double h  = std::sqrt(0.5);

    const std::array<std::pair<Point3, double>, 5> orbits{
      {{Point3{{1., 0., 0.}}, 0.0131915228736523218656},
       {Point3{{h, h, 0.}}, 0.0110240708453246126763},
       {Point3{{a1, a1, std::sqrt(1. - 2. * a1 * a1)}}, 0.0105389711137919592248},
       {Point3{{a2, a2, std::sqrt(1. - 2. * a2 * a2)}}, 0.0116569607153764003263},
       {Point3{{q, std::sqrt(1. - q * q), 0.}}, 0.0106608186964229203110}}};

    SphereRule rule;
    for (const auto &orbit : orbits)
      for (const Point3 &p : half_orbit(orbit.first))
        {
          rule.directions.emplace_back(dealii::Point<3>(p[0], p[1], p[2]));
          rule.weights.push_back(2. * orbit.second);
        }
    Assert(rule.size() == n_microsphere_directions, dealii::ExcInternalError());
    rule.compute_structure_tensors();
    return rule;
  }



  const SphereRule &
  microsphere_rule()
  {
    static const SphereRule rule = make_heo_xu_45_rule();
    return rule;
  }



  SphereRule
  read_sphere_rule_csv(const std::string &filename)
  {
    std::ifstream in(filename);
    if (!in)
      throw InputError("Cannot open the sphere rule file '" + filename + "'.");

    SphereRule   rule;
    std::string  line;
    unsigned int line_number = 0;
    while (std::getline(in, line))
      {
        ++line_number;
        if (line.find_first_not_of(" \t\r") == std::string::npos)
          continue;
        if (line_number == 1 && line.find_first_of("xXyYzZwW") != std::string::npos)
          continue; // header
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream    fields(line);
        std::array<double, 4> v;
        std::string           rest;
        if (!(fields >> v[0] >> v[1] >> v[2] >> v[3]) || (fields >> rest))
          throw InputError("Sphere rule file '" + filename + "', line " +
                           std::to_string(line_number) + ": expected four numbers x,y,z,w; got '" +
                           line + "'.");
        rule.directions.emplace_back(dealii::Point<3>(v[0], v[1], v[2]));
        rule.weights.push_back(v[3]);
      }
    if (rule.size() == 0)
      throw InputError("Sphere rule file '" + filename + "' contains no directions.");
    rule.compute_structure_tensors();
    return rule;
  }
} // namespace thrombosim::materials
