#pragma once
/// The two kinds of error (docs/design.md, "Conventions").
/// - InputError: bad user input (scene file, asset, option). It carries the file and
///   the field so that the application can print one clear line and exit non-zero.
/// - MLT_CHECK: a broken programmer invariant; throws std::logic_error. The library
///   never terminates the program.

#include <sstream>
#include <stdexcept>
#include <string>

namespace mlt {

class InputError : public std::runtime_error {
public:
    /// `file` may be empty (a command-line value); `field` is a JSON path such as
    /// "/materials/floor/roughness", or an option name such as "--spp".
    InputError(std::string file, std::string field, const std::string& message)
        : std::runtime_error(Format(file, field, message)),
          file_(std::move(file)),
          field_(std::move(field)),
          message_(message) {}
    const std::string& file() const { return file_; }
    const std::string& field() const { return field_; }
    const std::string& message() const { return message_; }

private:
    static std::string Format(const std::string& file, const std::string& field,
                              const std::string& message) {
        std::string s;
        if (!file.empty()) s += file + ": ";
        if (!field.empty()) s += field + ": ";
        return s + message;
    }
    std::string file_, field_, message_;
};

/// The file name of a source path, without its folders: messages that may reach a
/// user carry no build paths.
constexpr const char* SourceFileName(const char* path) {
    const char* name = path;
    for (const char* p = path; *p; ++p)
        if (*p == '/' || *p == '\\') name = p + 1;
    return name;
}

}  // namespace mlt

#define MLT_CHECK(cond)                                                                \
    do {                                                                               \
        if (!(cond)) {                                                                 \
            std::ostringstream mlt_check_os;                                           \
            mlt_check_os << "check failed: " #cond " ("                                \
                         << ::mlt::SourceFileName(__FILE__) << ":" << __LINE__ << ")"; \
            throw std::logic_error(mlt_check_os.str());                                \
        }                                                                              \
    } while (0)

#ifdef NDEBUG
#define MLT_DCHECK(cond) \
    do {                 \
    } while (0)
#else
#define MLT_DCHECK(cond) MLT_CHECK(cond)
#endif
