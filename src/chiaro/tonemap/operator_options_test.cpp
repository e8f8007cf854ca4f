#include "chiaro/core/error.h"
#include "chiaro/tonemap/operator_options.h"

#include <algorithm>
#include <gtest/gtest.h>

using namespace chiaro;
using json = nlohmann::json;

TEST(OperatorOptions, EveryRegistryParameterIsAnOption) {
    const std::vector<std::string> names = operatorOptionNames();
    for (const OperatorInfo& info : operatorRegistry())
        for (const OperatorParameter& p : info.parameters)
            EXPECT_NE(std::find(names.begin(), names.end(), p.name), names.end())
                << info.name << ": " << p.name;
}

TEST(OperatorOptions, FlagsAreTheBooleanOptions) {
    const std::vector<std::string> flags = operatorOptionFlags();
    EXPECT_EQ(flags, (std::vector<std::string>{"sensitivity", "veil", "acuity", "scotopic", "human",
                                               "blue shift"}));
    OperatorOptions o;
    for (const std::string& f : flags) EXPECT_NO_THROW(setOperatorOption(o, f, true)) << f;
}

TEST(OperatorOptions, ValuesReachTheSettings) {
    OperatorOptions o;
    setOperatorOption(o, "key", 0.25);
    setOperatorOption(o, "white", "max");
    setOperatorOption(o, "sigma_s", 12); // '_' for the space, as Python spells it
    setOperatorOption(o, "nits-per-unit", 100.0);
    setOperatorOption(o, "human", true);
    setOperatorOption(o, "scales", 6);
    setOperatorOption(o, "display model", "crt");
    ToneMapSettings s = toSettings(o);
    EXPECT_EQ(s.reinhard.key, 0.25);
    EXPECT_EQ(s.reinhardLocal.key, 0.25);
    EXPECT_EQ(s.reinhard.white, ReinhardParams::White::Max);
    EXPECT_EQ(s.durand.sigmaS, 12);
    EXPECT_EQ(s.ward.nitsPerUnit, 100);
    EXPECT_TRUE(s.ward.veil && s.ward.acuity && s.ward.scotopic && s.ward.sensitivity);
    EXPECT_EQ(s.reinhardLocal.scales, 6);
    EXPECT_TRUE(o.nitsGiven);
    // Given units win over a file's; without them the file's whiteLuminance sets them.
    ImageInfo info;
    info.whiteLuminance = 250.0;
    applyFileUnits(o, info, s);
    EXPECT_EQ(s.mantiuk08.nitsPerUnit, 100);
    OperatorOptions fresh;
    ToneMapSettings f = toSettings(fresh);
    applyFileUnits(fresh, info, f);
    EXPECT_EQ(f.mantiuk08.nitsPerUnit, 250);
    EXPECT_EQ(f.ward.nitsPerUnit, 250);
}

TEST(OperatorOptions, WrongNamesAndKindsAreOneLineErrors) {
    OperatorOptions o;
    try {
        setOperatorOption(o, "sigma", 1.0);
        FAIL();
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown tone-mapping option 'sigma'"),
                  std::string::npos);
        EXPECT_NE(std::string(e.what()).find("sigma s"), std::string::npos) << e.what();
    }
    EXPECT_THROW(setOperatorOption(o, "phi", "eight"), UsageError);
    EXPECT_THROW(setOperatorOption(o, "human", 1), UsageError);
    EXPECT_THROW(setOperatorOption(o, "scales", 2.5), UsageError);
    EXPECT_THROW(setOperatorOption(o, "display model", 3), UsageError);
    setOperatorOption(o, "key", "bright");
    try {
        (void)toSettings(o);
        FAIL();
    } catch (const ParameterError& e) {
        EXPECT_EQ(e.parameter(), "key");
        EXPECT_EQ(e.problem(), "must be 'auto' or a number (got 'bright')");
    }
}
