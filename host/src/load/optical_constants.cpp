// Named optical constants: Mitsuba's dielectric IOR table (Hecht's values, as its docs list
// them) and its conductor presets, whose measured spectral eta and k were converted to linear
// Rec.709 RGB with gilab's own spectrum conversion (spectrum.cpp; negative values clipped to 0).
#include "load/optical_constants.hpp"

#include <cctype>

namespace gilab {

namespace {

struct IorEntry {
    const char* name;
    float value;
};
const IorEntry kIors[] = {
    {"vacuum", 1.0f},      {"helium", 1.000036f},        {"hydrogen", 1.000132f},
    {"air", 1.000277f},    {"carbon dioxide", 1.00045f}, {"water", 1.3330f},
    {"acetone", 1.36f},    {"ethanol", 1.361f},          {"carbon tetrachloride", 1.461f},
    {"glycerol", 1.4729f}, {"benzene", 1.501f},          {"silicone oil", 1.52045f},
    {"bromine", 1.661f},   {"water ice", 1.31f},         {"fused quartz", 1.458f},
    {"pyrex", 1.470f},     {"acrylic glass", 1.49f},     {"polypropylene", 1.49f},
    {"bk7", 1.5046f},      {"sodium chloride", 1.544f},  {"amber", 1.55f},
    {"pet", 1.5750f},      {"diamond", 2.419f},
};

struct ConductorEntry {
    const char* name;
    float eta[3], k[3];
};
const ConductorEntry kConductors[] = {
    {"a-C", {2.9324f, 2.2311f, 1.9660f}, {0.8850f, 0.7999f, 0.8145f}},
    {"Na_palik", {0.0601f, 0.0562f, 0.0619f}, {3.1611f, 2.1191f, 1.5771f}},
    {"Ag", {0.1545f, 0.1170f, 0.1382f}, {4.7995f, 3.1330f, 2.1441f}},
    {"Nb", {3.4099f, 2.7934f, 2.3932f}, {3.4273f, 2.7421f, 2.5773f}},
    {"Nb_palik", {3.4099f, 2.7934f, 2.3932f}, {3.4273f, 2.7421f, 2.5773f}},
    {"Al", {1.6434f, 0.8857f, 0.5203f}, {9.1746f, 6.2875f, 4.8310f}},
    {"Ni_palik", {2.3547f, 1.6678f, 1.4653f}, {4.4748f, 3.0589f, 2.3425f}},
    {"AlAs", {3.5921f, 3.2359f, 2.2160f}, {0.0006f, 0.0000f, 0.0074f}},
    {"AlAs_palik", {3.5921f, 3.2359f, 2.2160f}, {0.0006f, 0.0000f, 0.0074f}},
    {"Rh", {2.5728f, 1.8647f, 1.5527f}, {6.7472f, 4.7154f, 3.9713f}},
    {"Rh_palik", {2.5728f, 1.8647f, 1.5527f}, {6.7472f, 4.7154f, 3.9713f}},
    {"AlSb", {0.0000f, 4.1291f, 4.6673f}, {0.0000f, 0.0921f, 1.2991f}},
    {"AlSb_palik", {0.0000f, 4.1291f, 4.6673f}, {0.0000f, 0.0921f, 1.2991f}},
    {"Se", {4.0612f, 2.8427f, 2.8177f}, {0.7577f, 0.6372f, 0.5210f}},
    {"Se_palik", {4.0612f, 2.8427f, 2.8177f}, {0.7577f, 0.6372f, 0.5210f}},
    {"Au", {0.1456f, 0.3729f, 1.4413f}, {3.9565f, 2.3955f, 1.6006f}},
    {"SiC", {3.1605f, 2.5297f, 2.4767f}, {0.0000f, 0.0000f, 0.0000f}},
    {"SiC_palik", {3.1605f, 2.5297f, 2.4767f}, {0.0000f, 0.0000f, 0.0000f}},
    {"Be", {4.1682f, 3.1907f, 2.7811f}, {3.8200f, 3.0151f, 2.8659f}},
    {"Be_palik", {4.1682f, 3.1907f, 2.7811f}, {3.8200f, 3.0151f, 2.8659f}},
    {"SnTe", {4.4974f, 1.9922f, 1.2791f}, {0.0000f, 0.0000f, 0.0000f}},
    {"SnTe_palik", {4.4974f, 1.9922f, 1.2791f}, {0.0000f, 0.0000f, 0.0000f}},
    {"Cr", {4.3458f, 2.9259f, 1.6525f}, {5.1864f, 4.2377f, 3.7513f}},
    {"Ta", {2.0637f, 2.3913f, 2.6260f}, {2.3909f, 1.7472f, 1.9447f}},
    {"Ta_palik", {2.0637f, 2.3913f, 2.6260f}, {2.3909f, 1.7472f, 1.9447f}},
    {"CsI", {2.1369f, 1.7048f, 1.6607f}, {0.0000f, 0.0000f, 0.0000f}},
    {"CsI_palik", {2.1369f, 1.7048f, 1.6607f}, {0.0000f, 0.0000f, 0.0000f}},
    {"Te", {7.3538f, 4.4965f, 2.6334f}, {3.2600f, 3.5246f, 3.2897f}},
    {"Te_palik", {7.3538f, 4.4965f, 2.6334f}, {3.2600f, 3.5246f, 3.2897f}},
    {"Cu", {0.2036f, 0.9220f, 1.1016f}, {3.8845f, 2.4633f, 2.1394f}},
    {"Cu_palik", {0.2159f, 0.9180f, 1.1018f}, {3.8930f, 2.4676f, 2.1339f}},
    {"ThF4", {1.8237f, 1.4444f, 1.3862f}, {0.0000f, 0.0000f, 0.0000f}},
    {"ThF4_palik", {1.8237f, 1.4444f, 1.3862f}, {0.0000f, 0.0000f, 0.0000f}},
    {"Cu2O", {3.5404f, 2.9533f, 2.7493f}, {0.1149f, 0.1932f, 0.6054f}},
    {"Cu2O_palik", {3.5404f, 2.9533f, 2.7493f}, {0.1149f, 0.1932f, 0.6054f}},
    {"TiC", {3.6840f, 2.8429f, 2.5795f}, {3.2508f, 2.3566f, 2.1703f}},
    {"TiC_palik", {3.6840f, 2.8429f, 2.5795f}, {3.2508f, 2.3566f, 2.1703f}},
    {"CuO", {3.2324f, 2.4529f, 2.2078f}, {0.5215f, 0.5696f, 0.7215f}},
    {"CuO_palik", {3.2324f, 2.4529f, 2.2078f}, {0.5215f, 0.5696f, 0.7215f}},
    {"TiN", {1.6402f, 1.1531f, 1.3781f}, {3.3469f, 1.9518f, 1.1003f}},
    {"TiN_palik", {1.6402f, 1.1531f, 1.3781f}, {3.3469f, 1.9518f, 1.1003f}},
    {"d-C", {2.7371f, 2.3085f, 2.2275f}, {0.0000f, 0.0000f, 0.0000f}},
    {"d-C_palik", {2.7371f, 2.3085f, 2.2275f}, {0.0000f, 0.0000f, 0.0000f}},
    {"TiO2", {3.4443f, 2.8054f, 2.9021f}, {0.0001f, 0.0000f, 0.0006f}},
    {"TiO2_palik", {3.4443f, 2.8054f, 2.9021f}, {0.0001f, 0.0000f, 0.0006f}},
    {"Hg", {2.3828f, 1.4462f, 0.9082f}, {6.2949f, 4.3838f, 3.4177f}},
    {"Hg_palik", {2.3828f, 1.4462f, 0.9082f}, {6.2949f, 4.3838f, 3.4177f}},
    {"VC", {3.6416f, 2.7581f, 2.5299f}, {3.0541f, 2.2036f, 1.9609f}},
    {"VC_palik", {3.6416f, 2.7581f, 2.5299f}, {3.0541f, 2.2036f, 1.9609f}},
    {"HgTe", {4.7586f, 3.2384f, 2.6570f}, {1.6332f, 1.5794f, 1.7281f}},
    {"HgTe_palik", {4.7586f, 3.2384f, 2.6570f}, {1.6332f, 1.5794f, 1.7281f}},
    {"V_palik", {4.2624f, 3.5182f, 2.7584f}, {3.4774f, 2.8934f, 3.1085f}},
    {"Ir", {3.0713f, 2.0877f, 1.6159f}, {5.5658f, 4.0765f, 3.2635f}},
    {"Ir_palik", {3.0713f, 2.0877f, 1.6159f}, {5.5658f, 4.0765f, 3.2635f}},
    {"VN", {2.8524f, 2.1237f, 1.9379f}, {3.0170f, 2.0616f, 1.6143f}},
    {"VN_palik", {2.8524f, 2.1237f, 1.9379f}, {3.0170f, 2.0616f, 1.6143f}},
    {"K", {0.0638f, 0.0465f, 0.0381f}, {2.0915f, 1.3536f, 0.9120f}},
    {"K_palik", {0.0638f, 0.0465f, 0.0381f}, {2.0915f, 1.3536f, 0.9120f}},
    {"W", {4.3504f, 3.3073f, 2.9949f}, {3.4860f, 2.6100f, 2.2707f}},
    {"Li", {0.2645f, 0.1961f, 0.2206f}, {3.5200f, 2.3187f, 1.6664f}},
    {"Li_palik", {0.2645f, 0.1961f, 0.2206f}, {3.5200f, 2.3187f, 1.6664f}},
    {"MgO", {2.0817f, 1.6532f, 1.5932f}, {0.0000f, 0.0000f, 0.0000f}},
    {"MgO_palik", {2.0817f, 1.6532f, 1.5932f}, {0.0000f, 0.0000f, 0.0000f}},
    {"Mo", {4.4642f, 3.5323f, 2.7730f}, {4.0942f, 3.4264f, 3.1475f}},
    {"Mo_palik", {4.4642f, 3.5323f, 2.7730f}, {4.0942f, 3.4264f, 3.1475f}},
};

} // namespace

std::optional<float> named_ior(const std::string& name) {
    std::string lower = name;
    for (char& c : lower)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    for (const IorEntry& e : kIors)
        if (lower == e.name) return e.value;
    return std::nullopt;
}

std::string ior_names() {
    std::string s;
    for (const IorEntry& e : kIors)
        s += (s.empty() ? "" : ", ") + std::string(e.name);
    return s;
}

std::optional<ConductorIor> conductor_preset(const std::string& name) {
    if (name == "none") return ConductorIor{Color(0.f), Color(1.f)};
    for (const ConductorEntry& e : kConductors)
        if (name == e.name)
            return ConductorIor{Color(e.eta[0], e.eta[1], e.eta[2]), Color(e.k[0], e.k[1], e.k[2])};
    return std::nullopt;
}

std::string conductor_names() {
    std::string s = "none";
    for (const ConductorEntry& e : kConductors)
        s += ", " + std::string(e.name);
    return s;
}

} // namespace gilab
