// The GPU disk AO pass against the CPU brute force it mirrors (same terms, same order of
// the sum): 1e-5 on a torus and on the bumpy sphere on its plane, every term and combination.
#include "chiaro/gpu/context.h"
#include "chiaro/render/disk_ao_pass.h"
#include "chiaro/scene/procedural.h"

#include <cmath>
#include <gtest/gtest.h>

namespace chiaro::render {

TEST(DiskAoPass, GpuEqualsTheCpuBruteForce) {
    gpu::EglContext context;
    const DiskAoPass pass;
    for (const Mesh& m : {makeTorus({0, 0, 0}, 2.0f, 0.7f, 32), makeBumpySphereOnPlane(1500)}) {
        const DiskElements e = diskElements(m);
        for (DiskTerm term : {DiskTerm::Shadow, DiskTerm::FormFactor})
            for (int passes : {1, 2, 3}) {
                DiskAoParams p;
                p.term = term;
                p.passes = passes;
                p.combine = passes == 3 ? DiskCombine::WeightedMinimum : DiskCombine::Mean;
                const std::vector<float> cpu = diskAoBruteForce(e, p);
                double ms = -1;
                const std::vector<float> gpu = pass.run(e, p, &ms);
                context.check("disk AO pass");
                ASSERT_EQ(gpu.size(), cpu.size());
                float worst = 0, lowest = 1;
                for (std::size_t i = 0; i < cpu.size(); ++i) {
                    worst = std::max(worst, std::abs(gpu[i] - cpu[i]));
                    lowest = std::min(lowest, cpu[i]);
                }
                EXPECT_LT(worst, 1e-5f) << e.size() << " elements, " << passes << " passes";
                EXPECT_LT(lowest, 0.9f); // something is occluded: the comparison has teeth
                EXPECT_GE(ms, 0.0);
            }
    }
    EXPECT_TRUE(pass.run(DiskElements{}, DiskAoParams{}).empty());
}

} // namespace chiaro::render
