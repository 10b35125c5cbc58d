#include "mlt/integrators/integrators.h"

#include "mlt/core/error.h"

namespace mlt {

std::unique_ptr<Integrator> MakeIntegrator(const std::string& name,
                                           const std::string& file,
                                           const std::string& field) {
    if (name == "pt") return std::make_unique<PathTracer>();
    if (name == "bdpt") return std::make_unique<Bdpt>();
    if (name == "mlt") return std::make_unique<Mlt>();
    throw InputError(file, field,
                     "unknown integrator '" + name + "' (known: pt, bdpt, mlt)");
}

}  // namespace mlt
