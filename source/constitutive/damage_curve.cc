#include <ldemfem/constitutive/damage_curve.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ldemfem
{
  namespace constitutive
  {
    DamageCurve::DamageCurve(std::vector<double> strain,
                             std::vector<double> damage)
      : kappa(std::move(strain))
      , d(std::move(damage))
    {
      auto fail = [](const std::string &what)
      { throw std::invalid_argument("damage curve: " + what); };
      if (kappa.size() != d.size())
        fail(std::to_string(kappa.size()) + " strains but "
             + std::to_string(d.size()) + " damages");
      if (kappa.size() < 2)
        fail("needs at least 2 points, has " + std::to_string(kappa.size()));
      if (d.front() != 0.0)
        fail("the first point's damage is " + std::to_string(d.front())
             + ", not 0 (the undamaged state)");
      for (std::size_t i = 0; i < kappa.size(); ++i)
      {
        const std::string at = "point " + std::to_string(i + 1) + ": ";
        if (!(std::isfinite(kappa[i]) && kappa[i] >= 0.0))
          fail(at + "strain " + std::to_string(kappa[i]) + " is not >= 0");
        if (!(d[i] >= 0.0 && d[i] < 1.0))
          fail(at + "damage " + std::to_string(d[i]) + " is outside [0, 1)");
        if (i > 0 && !(kappa[i] > kappa[i - 1]))
          fail(at + "strain " + std::to_string(kappa[i])
               + " is not above the one before");
        if (i > 0 && d[i] < d[i - 1])
          fail(at + "damage " + std::to_string(d[i])
               + " is below the one before (damage does not heal)");
      }
    }

    DamageCurve
    DamageCurve::from_secant(const std::vector<double> &strain,
                             const std::vector<double> &stress,
                             const double               initial_modulus)
    {
      if (!(initial_modulus > 0.0))
        throw std::invalid_argument(
          "damage curve: the initial modulus must be positive");
      std::vector<double> k{0.0}, damage{0.0};
      const std::size_t   n = std::min(strain.size(), stress.size());
      for (std::size_t i = 0; i < n; ++i)
      {
        if (!(strain[i] > k.back()))
          continue;
        const double secant = 1.0 - stress[i] / (initial_modulus * strain[i]);
        const double clipped
          = std::clamp(secant, 0.0, std::nextafter(1.0, 0.0));
        k.push_back(strain[i]);
        damage.push_back(std::max(damage.back(), clipped));
      }
      return DamageCurve(std::move(k), std::move(damage));
    }

    DamageCurve
    DamageCurve::read_csv(const std::string &file)
    {
      std::ifstream in(file);
      if (!in)
        throw std::runtime_error("cannot read the damage curve " + file);
      auto fail = [&](const std::string &what)
      { throw std::runtime_error("damage curve " + file + ": " + what); };
      std::string line;
      if (!std::getline(in, line))
        fail("empty file");
      std::vector<std::string> names;
      {
        std::stringstream header(line);
        std::string       name;
        while (std::getline(header, name, ','))
          names.push_back(name);
      }
      const auto column = [&](const std::string &name)
      {
        const auto it = std::find(names.begin(), names.end(), name);
        if (it == names.end())
          fail("no column '" + name + "' in its header");
        return std::size_t(it - names.begin());
      };
      const std::size_t   cs = column("strain"), cd = column("damage");
      std::vector<double> strain, damage;
      for (std::size_t row = 2; std::getline(in, line); ++row)
      {
        if (line.empty())
          continue;
        std::vector<std::string> cells;
        std::stringstream        fields(line);
        std::string              cell;
        while (std::getline(fields, cell, ','))
          cells.push_back(cell);
        if (cells.size() <= std::max(cs, cd))
          fail("row " + std::to_string(row) + " has too few columns");
        try
        {
          std::size_t used_s = 0, used_d = 0;
          strain.push_back(std::stod(cells[cs], &used_s));
          damage.push_back(std::stod(cells[cd], &used_d));
          if (used_s != cells[cs].size() || used_d != cells[cd].size())
            throw std::invalid_argument("trailing characters");
        }
        catch (const std::logic_error &)
        {
          fail("row " + std::to_string(row) + " is not numbers");
        }
      }
      try
      {
        return DamageCurve(std::move(strain), std::move(damage));
      }
      catch (const std::invalid_argument &e)
      {
        fail(e.what());
      }
      return {};
    }

    double
    DamageCurve::damage(const double equivalent_strain) const
    {
      if (kappa.empty() || !(equivalent_strain > kappa.front()))
        return 0.0;
      if (equivalent_strain >= kappa.back())
        return d.back();
      const std::size_t i
        = std::upper_bound(kappa.begin(), kappa.end(), equivalent_strain)
          - kappa.begin();
      const double t
        = (equivalent_strain - kappa[i - 1]) / (kappa[i] - kappa[i - 1]);
      return d[i - 1] + t * (d[i] - d[i - 1]);
    }
  } // namespace constitutive
} // namespace ldemfem
