// The GPU disk AO passes against the CPU code they mirror (same terms, same order of the
// sum): the brute force and the tree, 1e-5 on a torus and on the bumpy sphere on its plane,
// every term and combination.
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

TEST(DiskAoPass, GpuTreeEqualsTheCpuTree) {
    gpu::EglContext context;
    const DiskAoPass pass;
    for (const Mesh& m : {makeTorus({0, 0, 0}, 2.0f, 0.7f, 32), makeBumpySphereOnPlane(3000)}) {
        const DiskElements e = diskElements(m);
        const DiskTree tree = buildDiskTree(e);
        for (DiskTerm term : {DiskTerm::Shadow, DiskTerm::FormFactor})
            for (int passes : {1, 2, 3}) {
                DiskAoParams p;
                p.term = term;
                p.passes = passes;
                p.combine = passes == 3 ? DiskCombine::WeightedMinimum : DiskCombine::Mean;
                DiskHierarchyParams h;
                h.epsilon = passes == 2 ? 3.0f : 8.0f; // far nodes and the blend zone used
                const std::vector<float> cpu = diskAoHierarchy(e, tree, p, h);
                const std::vector<float> brute = diskAoBruteForce(e, p);
                double ms = -1;
                const std::vector<float> gpu = pass.runTree(e, tree, p, h, &ms);
                context.check("disk AO tree pass");
                ASSERT_EQ(gpu.size(), cpu.size());
                float worst = 0, fromBrute = 0;
                for (std::size_t i = 0; i < cpu.size(); ++i) {
                    worst = std::max(worst, std::abs(gpu[i] - cpu[i]));
                    fromBrute = std::max(fromBrute, std::abs(cpu[i] - brute[i]));
                }
                EXPECT_LT(worst, 1e-5f) << e.size() << " elements, " << passes << " passes";
                // The tree is not the brute force: the comparison is with the tree's own sums.
                EXPECT_GT(fromBrute, 1e-4f) << e.size() << " elements, " << passes << " passes";
                EXPECT_GE(ms, 0.0);
            }
    }
    EXPECT_TRUE(pass.runTree(DiskElements{}, DiskTree{}, DiskAoParams{}).empty());
}

} // namespace chiaro::render
