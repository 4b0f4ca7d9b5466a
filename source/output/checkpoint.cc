#include <ldemfem/output/checkpoint.h>

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace ldemfem
{
  namespace output
  {
    namespace
    {
      /// FNV-1a over 8-byte words.
      class Hasher
      {
      public:
        void
        add(const void *data, const std::size_t bytes)
        {
          const auto *p = static_cast<const unsigned char *>(data);
          std::size_t i = 0;
          for (; i + 8 <= bytes; i += 8)
          {
            std::uint64_t word = 0;
            for (unsigned int k = 0; k < 8; ++k)
              word |= std::uint64_t(p[i + k]) << (8 * k);
            mix(word);
          }
          if (i < bytes)
          {
            std::uint64_t word = 0;
            for (unsigned int k = 0; i + k < bytes; ++k)
              word |= std::uint64_t(p[i + k]) << (8 * k);
            mix(word);
          }
        }

        void
        add_entry(const std::string &name,
                  const void        *data,
                  const std::size_t  bytes)
        {
          add(name.data(), name.size());
          const std::uint64_t n = bytes;
          add(&n, sizeof(n));
          add(data, bytes);
        }

        std::uint64_t hash = 0xcbf29ce484222325ull;

      private:
        void
        mix(const std::uint64_t word)
        {
          hash ^= word;
          hash *= 0x100000001b3ull;
        }
      };

      /// Closes an HDF5 identifier when it goes out of scope.
      class Handle
      {
      public:
        Handle(const hid_t id, herr_t (*close)(hid_t))
          : id(id)
          , close(close)
        {
        }
        ~Handle()
        {
          if (id >= 0)
            close(id);
        }
        Handle(const Handle &)            = delete;
        Handle &operator=(const Handle &) = delete;
                operator hid_t() const
        {
          return id;
        }
        bool
        valid() const
        {
          return id >= 0;
        }

      private:
        hid_t id;
        herr_t (*close)(hid_t);
      };

      void
      quiet_hdf5()
      {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
      }

      void
      write_dataset(const hid_t        group,
                    const std::string &name,
                    const hid_t        type,
                    const void        *data,
                    const std::size_t  n,
                    const std::string &path)
      {
        const hsize_t dims[1] = {n};
        Handle        space(H5Screate_simple(1, dims, nullptr), H5Sclose);
        Handle        set(H5Dcreate2(group,
                              name.c_str(),
                              type,
                              space,
                              H5P_DEFAULT,
                              H5P_DEFAULT,
                              H5P_DEFAULT),
                   H5Dclose);
        if (!space.valid() || !set.valid()
            || (n > 0
                && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data)
                     < 0))
          throw CheckpointError("cannot write dataset '" + name + "' of '"
                                + path + "'");
      }

      void
      write_attribute(const hid_t         object,
                      const char         *name,
                      const std::uint64_t value,
                      const std::string  &path)
      {
        Handle space(H5Screate(H5S_SCALAR), H5Sclose);
        Handle attribute(
          H5Acreate2(
            object, name, H5T_NATIVE_UINT64, space, H5P_DEFAULT, H5P_DEFAULT),
          H5Aclose);
        if (!attribute.valid()
            || H5Awrite(attribute, H5T_NATIVE_UINT64, &value) < 0)
          throw CheckpointError(std::string("cannot write attribute ") + name
                                + " of '" + path + "'");
      }

      bool
      read_attribute(const hid_t object, const char *name, std::uint64_t &value)
      {
        if (H5Aexists(object, name) <= 0)
          return false;
        Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
        return attribute.valid()
               && H5Aread(attribute, H5T_NATIVE_UINT64, &value) >= 0;
      }

      /// The names of the members of @p group, in the order of their names.
      std::vector<std::string>
      member_names(const hid_t group)
      {
        std::vector<std::string> names;
        H5G_info_t               info;
        if (H5Gget_info(group, &info) < 0)
          return names;
        for (hsize_t i = 0; i < info.nlinks; ++i)
        {
          const ssize_t size = H5Lget_name_by_idx(
            group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
          if (size < 0)
            return {};
          std::string name(size, '\0');
          H5Lget_name_by_idx(group,
                             ".",
                             H5_INDEX_NAME,
                             H5_ITER_INC,
                             i,
                             name.data(),
                             size + 1,
                             H5P_DEFAULT);
          names.push_back(name);
        }
        return names;
      }

      /// Read every dataset of group @p group_name into @p out (a map of
      /// vectors of T, or of strings when T is char), or into the vector
      /// @p in_place gives for its name if that has the dataset's size; the
      /// names of those read in place.
      template <typename T, typename Map>
      std::vector<std::string>
      read_group(const hid_t                                    file,
                 const char                                    *group_name,
                 const hid_t                                    type,
                 Map                                           &out,
                 const std::string                             &path,
                 const std::map<std::string, std::vector<T> *> &in_place = {})
      {
        Handle group(H5Gopen2(file, group_name, H5P_DEFAULT), H5Gclose);
        if (!group.valid())
          throw CheckpointError("'" + path + "' has no group " + group_name
                                + ": corrupt or not an ldemfem checkpoint");
        std::vector<std::string> read_in_place;
        for (const std::string &name : member_names(group))
        {
          Handle set(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose);
          Handle space(set.valid() ? H5Dget_space(set) : -1, H5Sclose);
          const hssize_t n
            = space.valid() ? H5Sget_simple_extent_npoints(space) : -1;
          if (n < 0)
            throw CheckpointError("cannot read dataset '" + name + "' of '"
                                  + path + "': corrupt or truncated");
          const auto      given = in_place.find(name);
          std::vector<T> *into  = nullptr;
          if (given != in_place.end()
              && given->second->size() == static_cast<std::size_t>(n))
          {
            into = given->second;
            read_in_place.push_back(name);
          }
          else
          {
            into = &out[name];
            into->resize(n);
          }
          if (n > 0
              && H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, into->data())
                   < 0)
            throw CheckpointError("cannot read dataset '" + name + "' of '"
                                  + path + "': corrupt or truncated");
        }
        return read_in_place;
      }

      void
      sync_path(const std::string &path, const int flags)
      {
        const int fd = ::open(path.c_str(), flags);
        if (fd < 0)
          throw CheckpointError("cannot open '" + path + "' to sync it");
        const int status = ::fsync(fd);
        ::close(fd);
        if (status != 0)
          throw CheckpointError("cannot sync '" + path + "' to disk");
      }

      /// The reals of @p checkpoint, owned and borrowed, by name.
      std::map<std::string, RealsView>
      all_reals(const Checkpoint &checkpoint)
      {
        std::map<std::string, RealsView> all;
        for (const auto &[name, values] : checkpoint.reals)
          all[name] = {values.data(), values.size()};
        for (const auto &[name, view] : checkpoint.borrowed_reals)
          if (!all.emplace(name, view).second)
            throw std::logic_error("checkpoint entry '" + name
                                   + "' both owned and borrowed");
        return all;
      }

      /// checkpoint_checksum() of @p reals with the integers and texts of
      /// @p checkpoint.
      std::uint64_t
      checksum(const std::map<std::string, RealsView> &reals,
               const Checkpoint                       &checkpoint)
      {
        Hasher h;
        for (const auto &[name, view] : reals)
          h.add_entry(name, view.data, view.size * sizeof(double));
        for (const auto &[name, values] : checkpoint.integers)
          h.add_entry(name,
                      values.data(),
                      values.size() * sizeof(std::uint64_t));
        for (const auto &[name, text] : checkpoint.texts)
          h.add_entry(name, text.data(), text.size());
        return h.hash;
      }
    } // namespace

    std::uint64_t
    checkpoint_checksum(const Checkpoint &checkpoint)
    {
      return checksum(all_reals(checkpoint), checkpoint);
    }

    void
    write_checkpoint(const std::string &path, const Checkpoint &checkpoint)
    {
      quiet_hdf5();
      const std::string tmp = path + ".tmp";
      {
        Handle file(
          H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
          H5Fclose);
        if (!file.valid())
          throw CheckpointError("cannot create '" + tmp + "'");
        write_attribute(file, "format_version", checkpoint_format_version, tmp);
        const std::map<std::string, RealsView> reals = all_reals(checkpoint);
        write_attribute(file, "checksum", checksum(reals, checkpoint), tmp);
        const auto group = [&](const char *name)
        {
          const hid_t id
            = H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
          if (id < 0)
            throw CheckpointError("cannot create group " + std::string(name)
                                  + " in '" + tmp + "'");
          return id;
        };
        {
          Handle g(group("reals"), H5Gclose);
          for (const auto &[name, view] : reals)
            write_dataset(
              g, name, H5T_NATIVE_DOUBLE, view.data, view.size, tmp);
        }
        {
          Handle g(group("integers"), H5Gclose);
          for (const auto &[name, values] : checkpoint.integers)
            write_dataset(
              g, name, H5T_NATIVE_UINT64, values.data(), values.size(), tmp);
        }
        {
          Handle g(group("texts"), H5Gclose);
          for (const auto &[name, text] : checkpoint.texts)
            write_dataset(
              g, name, H5T_NATIVE_UCHAR, text.data(), text.size(), tmp);
        }
        if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0)
          throw CheckpointError("cannot flush '" + tmp + "'");
      }
      sync_path(tmp, O_RDONLY);
      std::error_code ec;
      std::filesystem::rename(tmp, path, ec);
      if (ec)
        throw CheckpointError("cannot rename '" + tmp + "' to '" + path
                              + "': " + ec.message());
      const auto directory = std::filesystem::path(path).parent_path();
      sync_path(directory.empty() ? "." : directory.string(),
                O_RDONLY | O_DIRECTORY);
    }

    Checkpoint
    read_checkpoint(
      const std::string                                  &path,
      const std::map<std::string, std::vector<double> *> &reals_in_place)
    {
      quiet_hdf5();
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec))
        throw CheckpointError("checkpoint '" + path + "' does not exist");
      if (H5Fis_hdf5(path.c_str()) <= 0)
        throw CheckpointError("checkpoint '" + path
                              + "' is not an HDF5 file (corrupt or truncated)");
      Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
      if (!file.valid())
        throw CheckpointError("checkpoint '" + path
                              + "' cannot be opened (corrupt or truncated)");
      std::uint64_t version = 0, stored = 0;
      if (!read_attribute(file, "format_version", version)
          || !read_attribute(file, "checksum", stored))
        throw CheckpointError("checkpoint '" + path
                              + "' has no format version or checksum (corrupt, "
                                "truncated or not an ldemfem checkpoint)");
      if (version != checkpoint_format_version)
        throw CheckpointError("checkpoint '" + path + "' has format version "
                              + std::to_string(version)
                              + ", this ldemfem reads "
                              + std::to_string(checkpoint_format_version));
      Checkpoint                               checkpoint;
      std::map<std::string, std::vector<char>> texts;
      const std::vector<std::string>           in_place
        = read_group<double>(file,
                             "reals",
                             H5T_NATIVE_DOUBLE,
                             checkpoint.reals,
                             path,
                             reals_in_place);
      read_group<std::uint64_t>(
        file, "integers", H5T_NATIVE_UINT64, checkpoint.integers, path);
      read_group<char>(file, "texts", H5T_NATIVE_UCHAR, texts, path);
      for (const auto &[name, bytes] : texts)
        checkpoint.texts[name] = std::string(bytes.begin(), bytes.end());
      // What was read in place counts as borrowed for the checksum.
      for (const std::string &name : in_place)
      {
        const std::vector<double> &values = *reals_in_place.at(name);
        checkpoint.borrowed_reals[name]   = {values.data(), values.size()};
      }
      const std::uint64_t actual = checkpoint_checksum(checkpoint);
      checkpoint.borrowed_reals.clear();
      if (actual != stored)
      {
        char message[64];
        std::snprintf(message,
                      sizeof(message),
                      "%016llx, stored %016llx",
                      static_cast<unsigned long long>(actual),
                      static_cast<unsigned long long>(stored));
        throw CheckpointError("checkpoint '" + path
                              + "' is corrupt: its checksum is " + message);
      }
      // A name of reals_in_place the file lacks: an empty entry of the
      // reals, as for one of another size.
      for (const auto &entry : reals_in_place)
        if (std::find(in_place.begin(), in_place.end(), entry.first)
            == in_place.end())
          checkpoint.reals.try_emplace(entry.first);
      return checkpoint;
    }

    std::string
    checkpoint_file_name(const std::uint64_t step)
    {
      char name[64];
      std::snprintf(name,
                    sizeof(name),
                    "checkpoint-%010llu.h5",
                    static_cast<unsigned long long>(step));
      return name;
    }

    std::vector<std::string>
    list_checkpoints(const std::string &directory)
    {
      namespace fs = std::filesystem;
      std::vector<std::pair<unsigned long long, std::string>> found;
      std::error_code                                         ec;
      if (!fs::is_directory(directory, ec))
        return {};
      for (const auto &entry : fs::directory_iterator(directory, ec))
      {
        const std::string  name    = entry.path().filename().string();
        unsigned long long step    = 0;
        char               tail[8] = {0};
        if (name.size() == std::string("checkpoint-0000000000.h5").size()
            && std::sscanf(name.c_str(), "checkpoint-%10llu.%3s", &step, tail)
                 == 2
            && std::strcmp(tail, "h5") == 0)
          found.emplace_back(step, entry.path().string());
      }
      std::sort(found.begin(), found.end());
      std::vector<std::string> paths;
      for (const auto &f : found)
        paths.push_back(f.second);
      return paths;
    }

    void
    remove_old_checkpoints(const std::string &directory, const std::size_t keep)
    {
      const std::vector<std::string> paths = list_checkpoints(directory);
      std::error_code                ec;
      for (std::size_t i = 0; i + keep < paths.size(); ++i)
        std::filesystem::remove(paths[i], ec);
    }
  } // namespace output
} // namespace ldemfem
