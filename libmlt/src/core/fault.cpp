#include "mlt/core/fault.h"

#include <cstdlib>
#include <cstring>

namespace mlt {
namespace {

struct Named {
    Fault fault;
    const char* name;
};
constexpr Named kFaults[] = {
    {Fault::MltTransmittance, "mlt-transmittance"},
    {Fault::PtTransmittance, "pt-transmittance"},
    {Fault::SensorJacobian, "sensor-jacobian"},
    {Fault::WrongRefractionJacobian, "refraction-jacobian"},
};

Fault ReadFault() {
    const char* s = std::getenv("MLT_TEST_FAULT");
    if (!s) return Fault::None;
    for (const Named& n : kFaults)
        if (std::strcmp(s, n.name) == 0) return n.fault;
    return Fault::None;
}

}  // namespace

Fault ActiveFault() {
    static const Fault active = ReadFault();
    return active;
}

std::string FaultNames() {
    std::string names;
    for (const Named& n : kFaults)
        names += (names.empty() ? "" : " ") + std::string(n.name);
    return names;
}

}  // namespace mlt
