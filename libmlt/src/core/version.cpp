#include "mlt/core/version.h"

namespace mlt {

const char* Version() { return MLT_VERSION_STRING; }

}  // namespace mlt
