#include "support/render.h"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>

#include "mlt/scene/scene_parser.h"

namespace mlt::test {

RenderResult RenderSceneJson(const std::string& json, int threads,
                             const std::string& directory) {
    return RenderSceneJsonWith(json, RenderControl(), threads, directory);
}

RenderResult RenderSceneJsonWith(const std::string& json, const RenderControl& control,
                                 int threads, const std::string& directory) {
    SceneDesc desc = ParseSceneString(json, "test.json", directory);
    desc.render.threads = threads;
    std::unique_ptr<const Scene> scene = Scene::Build(desc);
    auto integrator =
        MakeIntegrator(desc.render.integrator, desc.file, "/render/integrator");
    ThreadPool pool(threads);
    return integrator->Render(*scene, pool, control);
}

PixelMean MeanOverPixels(const Image& img, int channel) {
    double sum = 0, sum2 = 0;
    for (const RGB& p : img.pixels) {
        double v = channel < 0 ? p.Luminance() : p[channel];
        sum += v;
        sum2 += v * v;
    }
    double n = double(img.pixels.size());
    PixelMean m;
    m.mean = sum / n;
    double var = std::max(0.0, (sum2 / n - m.mean * m.mean) * n / (n - 1));
    m.stdErr = std::sqrt(var / n);
    return m;
}

CommandResult RunCommand(const std::string& command) {
    CommandResult r;
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe) return r;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
    int status = pclose(pipe);
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

}  // namespace mlt::test
