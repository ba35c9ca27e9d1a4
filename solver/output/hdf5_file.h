// A small RAII layer over the HDF5 C API: one open file, datasets and attributes by path,
// every failure an InputError that names the file and the object (a FileError when data
// cannot be written, as on a full disk).
//
// Why not the HDF5 C++ API: Debian's libhdf5-cpp is built separately from the C library and
// adds nothing we need; the C API is stable across 1.10 and 1.12 for the calls used here.
//
// HDF5 (Debian's serial build) is not thread-safe: use HDF5 from one thread at a time in the
// whole process, not only per file.
//
// Example:
//   {
//       Hdf5File f = Hdf5File::create("run/checkpoint.h5");
//       f.writeDoubles("/particles/position", pos.data(), {n, 3});   // groups made on demand
//       f.writeAttribute("/", "time", 0.25);
//       f.close();                                                  // throws if flushing fails
//   }
//   Hdf5File g = Hdf5File::openReadOnly("run/checkpoint.h5");
//   Hdf5Shape shape;
//   std::vector<double> pos = g.readDoubles("/particles/position", &shape);  // shape {n, 3}
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sdfdem {

/// Dimensions of a dataset, slowest-varying first (C order). Empty means a scalar dataset.
using Hdf5Shape = std::vector<std::uint64_t>;

class Hdf5File {
  public:
    /// A new file for `path`, built in memory and written there, whole and every write checked,
    /// by close() (truncating an existing file); destroyed unclosed, it writes nothing.
    static Hdf5File create(const std::filesystem::path& path);
    /// Opens a file sdfdem wrote. Throws FileError for a missing file, one that is not HDF5,
    /// one without sdfdem's checksum in its user block, or one whose bytes no longer match it:
    /// HDF5 never parses a damaged file (HDF5 1.10 can crash on damaged metadata).
    static Hdf5File openReadOnly(const std::filesystem::path& path);
    /// The same, for changing it in place; close() writes the checksum of the changed file.
    static Hdf5File openReadWrite(const std::filesystem::path& path);

    ~Hdf5File();
    Hdf5File(Hdf5File&& other) noexcept;
    Hdf5File& operator=(Hdf5File&& other) noexcept;
    Hdf5File(const Hdf5File&) = delete;
    Hdf5File& operator=(const Hdf5File&) = delete;

    const std::filesystem::path& path() const { return path_; }
    bool isOpen() const { return id_ >= 0; }

    /// Closes the file now and reports a failure to write it (FileError: a full disk, a path
    /// that cannot be created), which the destructor cannot. Call it before
    /// AtomicFile::commit(). Idempotent.
    void close();

    // ---- datasets -------------------------------------------------------------------------
    /// Numeric datasets written from now on with at least `minRows` rows (their first
    /// dimension) are stored chunked, byte-shuffled and deflate-compressed at `level` (1–9;
    /// 0 turns it off again). HDF5 decompresses on reading, so h5py, ParaView and this class
    /// read them as before. Scalars, empty datasets and strings are stored as they are.
    /// @param level    zlib level: 1 is fastest, 9 smallest
    /// @param minRows  the smallest dataset (first dimension) worth a chunk index, >= 1
    void setCompression(int level, std::uint64_t minRows = 1);

    // Writing: `path` is absolute ("/a/b/c") or relative to the root; missing groups are
    // created. An existing dataset at `path` is replaced (HDF5 does not reclaim its space).
    // `data` holds the product of `shape` values in C order; it may be null if that is 0.

    /// @param path   dataset path, e.g. "/particles/position"
    /// @param data   product(shape) values, row-major
    /// @param shape  dimensions; {} is a scalar, {0} or {0, 3} an empty dataset
    void writeDoubles(const std::string& path, const double* data, const Hdf5Shape& shape);
    void writeFloats(const std::string& path, const float* data, const Hdf5Shape& shape);
    void writeInt64s(const std::string& path, const std::int64_t* data, const Hdf5Shape& shape);
    void writeUInt64s(const std::string& path, const std::uint64_t* data, const Hdf5Shape& shape);
    void writeUInt32s(const std::string& path, const std::uint32_t* data, const Hdf5Shape& shape);
    void writeUInt8s(const std::string& path, const std::uint8_t* data, const Hdf5Shape& shape);
    /// A 1-D dataset of fixed-length strings (padded to the longest), e.g. material names.
    void writeStrings(const std::string& path, const std::vector<std::string>& values);

    // Reading: the values in C order; `shape`, if given, receives the dimensions. HDF5
    // converts between sizes of one kind (float32 → double, uint32 → uint64), but reading an
    // integer dataset as floating point or the reverse is refused, since that is a mistake in
    // the path rather than a wish to convert. Throws InputError naming file and dataset.

    std::vector<double> readDoubles(const std::string& path, Hdf5Shape* shape = nullptr) const;
    std::vector<float> readFloats(const std::string& path, Hdf5Shape* shape = nullptr) const;
    std::vector<std::int64_t> readInt64s(const std::string& path, Hdf5Shape* shape = nullptr) const;
    std::vector<std::uint64_t> readUInt64s(const std::string& path,
                                           Hdf5Shape* shape = nullptr) const;
    std::vector<std::uint32_t> readUInt32s(const std::string& path,
                                           Hdf5Shape* shape = nullptr) const;
    std::vector<std::uint8_t> readUInt8s(const std::string& path, Hdf5Shape* shape = nullptr) const;
    /// Fixed- or variable-length strings (files written by h5py use the latter).
    std::vector<std::string> readStrings(const std::string& path) const;

    /// The dimensions of a dataset without reading it.
    Hdf5Shape datasetShape(const std::string& path) const;

    // ---- attributes -----------------------------------------------------------------------
    // On the group or dataset at `objectPath` ("/" for the file); a missing object is
    // created as a group. An existing attribute of that name is replaced.

    /// @param objectPath  group or dataset carrying the attribute
    /// @param name        attribute name
    /// @param value       scalar value; strings are stored fixed-length
    void writeAttribute(const std::string& objectPath, const std::string& name, double value);
    void writeAttribute(const std::string& objectPath, const std::string& name, std::int64_t value);
    void writeAttribute(const std::string& objectPath, const std::string& name,
                        std::uint64_t value);
    void writeAttribute(const std::string& objectPath, const std::string& name,
                        const std::string& value);
    /// Without these, a literal 3 would be ambiguous and "abc" would not pick std::string.
    void writeAttribute(const std::string& objectPath, const std::string& name, int value) {
        writeAttribute(objectPath, name, static_cast<std::int64_t>(value));
    }
    void writeAttribute(const std::string& objectPath, const std::string& name, const char* value) {
        writeAttribute(objectPath, name, std::string(value));
    }

    double readAttributeDouble(const std::string& objectPath, const std::string& name) const;
    /// Any integer attribute (HDF5 converts; an out-of-range value fails).
    std::int64_t readAttributeInt(const std::string& objectPath, const std::string& name) const;
    std::string readAttributeString(const std::string& objectPath, const std::string& name) const;
    bool hasAttribute(const std::string& objectPath, const std::string& name) const;

    // ---- structure ------------------------------------------------------------------------

    /// True if `path` names a group or dataset that can be opened; "/" always exists. An
    /// external link whose target file is missing does not exist.
    bool exists(const std::string& path) const;
    /// Names of the links (groups, datasets, external links) in a group, sorted.
    std::vector<std::string> children(const std::string& groupPath) const;

    /// Makes `linkPath` an external link to `targetObjectPath` in `targetFile`. A relative
    /// `targetFile` is found relative to this file's directory when the link is followed
    /// (HDF5 tries that before the working directory), so a directory of files can move.
    /// @param linkPath          link to create, e.g. "/snapshot_000001"
    /// @param targetFile        e.g. "snapshots/000001.h5"
    /// @param targetObjectPath  object in the target file, e.g. "/"
    void createExternalLink(const std::string& linkPath, const std::string& targetFile,
                            const std::string& targetObjectPath);

  private:
    Hdf5File(std::filesystem::path path, std::int64_t id) : path_(std::move(path)), id_(id) {}
    void writeNumbers(const std::string& path, std::int64_t memType, std::int64_t fileType,
                      const void* data, const Hdf5Shape& shape);
    template <typename T>
    std::vector<T> readAs(const std::string& path, std::int64_t memType, bool integer,
                          Hdf5Shape* shape) const;
    void writeScalarAttribute(const std::string& objectPath, const std::string& name,
                              std::int64_t memType, std::int64_t fileType, const void* value);
    void readScalarAttribute(const std::string& objectPath, const std::string& name,
                             std::int64_t memType, bool integer, void* value) const;
    [[noreturn]] void fail(const std::string& what, const std::string& object) const;
    [[noreturn]] void failWrite(const std::string& what, const std::string& object) const;
    [[noreturn]] void notA(const char* kind, const std::string& object) const;
    void requireOpen(const std::string& object) const;

    std::filesystem::path path_;
    std::int64_t id_ = -1;   ///< hid_t of the file (int64_t in HDF5 ≥ 1.10), -1 when closed
    bool inMemory_ = false;  ///< made by create(): written to path_ by close(), not before
    bool writable_ = false;  ///< opened by openReadWrite(): its checksum is rewritten at close
    int deflateLevel_ = 0;   ///< setCompression(): 0 stores datasets contiguous, uncompressed
    std::uint64_t compressMinRows_ = 1;
};

}  // namespace sdfdem
