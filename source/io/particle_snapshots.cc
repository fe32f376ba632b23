#include <deal.II/base/utilities.h>

#include <flotsam/core/input_error.h>
#include <flotsam/io/particle_snapshots.h>

#include <hdf5.h>

#include <cmath>
#include <filesystem>

namespace flotsam::io
{
  namespace
  {
    std::string
    group_name(const unsigned int k)
    {
      return "snapshot_" + dealii::Utilities::int_to_string(k, 5);
    }

    // Read-only, with HDF5's C API: deal.II's wrappers open files for
    // writing too and throw on a missing name, while the number of
    // snapshots is not stored and a snapshot without particles has no
    // datasets.
    class ReadOnlyFile
    {
    public:
      explicit ReadOnlyFile(const std::string &filename)
        : name(filename)
        , id(H5Fopen(filename.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT))
      {
        if (id < 0)
          throw RunError("cannot open '" + filename + "' (not an HDF5 file?)");
      }
      ~ReadOnlyFile()
      {
        H5Fclose(id);
      }

      bool
      has(const std::string &path) const
      {
        return H5Lexists(id, path.c_str(), H5P_DEFAULT) > 0;
      }

      double
      attribute(const std::string &object, const std::string &attribute) const
      {
        double      value = 0.;
        const hid_t a = H5Aopen_by_name(id, object.c_str(), attribute.c_str(), H5P_DEFAULT,
                                        H5P_DEFAULT);
        const bool  ok = a >= 0 && H5Aread(a, H5T_NATIVE_DOUBLE, &value) >= 0;
        if (a >= 0)
          H5Aclose(a);
        if (!ok)
          throw RunError("'" + name + "': cannot read " + object + "/" + attribute);
        return value;
      }

      std::vector<double>
      dataset(const std::string &path) const
      {
        const hid_t d     = H5Dopen2(id, path.c_str(), H5P_DEFAULT);
        const hid_t space = d >= 0 ? H5Dget_space(d) : -1;
        const auto  n     = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
        std::vector<double> values(n > 0 ? n : 0);
        const bool          ok =
          n >= 0 && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                            values.data()) >= 0;
        if (space >= 0)
          H5Sclose(space);
        if (d >= 0)
          H5Dclose(d);
        if (!ok)
          throw RunError("'" + name + "': cannot read " + path);
        return values;
      }

    private:
      std::string name;
      hid_t       id;
    };
  } // namespace

  void
  for_each_particle_snapshot(const std::string                                   &filename,
                             const std::function<void(const ParticleSnapshot &)> &visit)
  {
    if (!std::filesystem::exists(filename))
      throw RunError("there is no '" + filename + "'");
    const ReadOnlyFile file(filename);
    for (unsigned int k = 0; file.has(group_name(k)); ++k)
      {
        const std::string group = group_name(k);
        ParticleSnapshot  s;
        s.time = file.attribute(group, "time");
        if (file.has(group + "/density_class") && file.has(group + "/position"))
          {
            const auto classes = file.dataset(group + "/density_class");
            s.position         = file.dataset(group + "/position");
            if (s.position.size() != 3 * classes.size())
              throw RunError("'" + filename + "', " + group +
                             ": positions and density classes do not match");
            for (const double c : classes)
              s.density_class.push_back(static_cast<unsigned int>(std::lround(c)));
          }
        visit(s);
      }
  }
} // namespace flotsam::io
