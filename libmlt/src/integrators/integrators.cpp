#include "mlt/integrators/integrators.h"

#include "mlt/core/error.h"

namespace mlt {

const char* ToString(StopReason r) {
    switch (r) {
        case StopReason::Done:
            return "done";
        case StopReason::TargetError:
            return "target error";
        case StopReason::TimeLimit:
            return "time limit";
        case StopReason::Cancelled:
            return "cancelled";
    }
    return "?";
}

bool Uncapped(const RenderDesc& rd, const RenderControl& control, bool mlt) {
    return control.uncapped ||
           (rd.targetError > 0 && !(mlt ? rd.mutationsGiven : rd.sppGiven));
}

std::unique_ptr<Integrator> MakeIntegrator(const std::string& name,
                                           const std::string& file,
                                           const std::string& field) {
    if (name == "pt") return std::make_unique<PathTracer>();
    if (name == "bdpt") return std::make_unique<Bdpt>();
    if (name == "mlt") return std::make_unique<Mlt>();
    if (name == "auto") return std::make_unique<AutoIntegrator>();
    throw InputError(file, field,
                     "unknown integrator '" + name + "' (known: pt, bdpt, mlt, auto)");
}

}  // namespace mlt
