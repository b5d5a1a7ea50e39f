// One rule per parameter: Core's table (parameterRules) is what Core enforces, and the domains of
// Plugin/PointMorph.xml (IntRangeDomain, DoubleRangeDomain, EnumerationDomain) carry the same bounds.
#include "MorphOptions.h"
#include "Geometry/Validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

using namespace pointmorph;

namespace
{
/// How the XML's help says a rule's range: as rangeText, but "(a, b]" in words ("above a, at most b").
/// Its lone closing bracket would stop ParaView 5.11's help generator, which splits the generated page
/// list as a CMake list, and the next filter's help page would be lost (PointMorph.Help.OnePageAFilter).
std::string helpRangeText(const ParameterRule& rule)
{
  const std::string text = rangeText(rule);
  if (!(rule.minimumExcluded && !rule.maximumExcluded && std::isfinite(rule.maximum)))
  {
    return text;
  }
  const std::size_t comma = text.find(", ");
  return "above " + text.substr(1, comma - 1) + ", at most " +
    text.substr(comma + 2, text.size() - comma - 3);
}

/// What the XML says about one property.
struct XmlProperty
{
  bool integer = false;
  bool hasRange = false, hasMin = false, hasMax = false;
  double min = 0, max = 0;
  std::vector<double> entries; ///< EnumerationDomain values
  std::string defaultValue;
  std::string documentation;
};

std::string attribute(const std::string& tag, const char* name)
{
  std::smatch m;
  const std::regex re(std::string("\\b") + name + "=\"([^\"]*)\"");
  return std::regex_search(tag, m, re) ? m[1].str() : std::string();
}

/// The Int/DoubleVectorProperty elements of the XML, by name (a small regex reader: the file is ours).
std::map<std::string, XmlProperty> readXml(const char* path = POINTMORPH_XML)
{
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string xml = buffer.str();
  EXPECT_FALSE(xml.empty()) << "cannot read " << path;
  std::map<std::string, XmlProperty> properties;
  const std::regex block("<(Int|Double)VectorProperty\\b([^>]*)>([\\s\\S]*?)</\\1VectorProperty>");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), block); it != std::sregex_iterator(); ++it)
  {
    const std::string head = (*it)[2].str(), body = (*it)[3].str();
    if (attribute(head, "information_only") == "1")
    {
      continue;
    }
    XmlProperty p;
    p.integer = (*it)[1].str() == "Int";
    p.defaultValue = attribute(head, "default_values");
    std::smatch m;
    if (std::regex_search(body, m, std::regex("<(Int|Double)RangeDomain\\b([^>]*)/>")))
    {
      p.hasRange = true;
      const std::string min = attribute(m[2].str(), "min"), max = attribute(m[2].str(), "max");
      p.hasMin = !min.empty();
      p.hasMax = !max.empty();
      p.min = p.hasMin ? std::strtod(min.c_str(), nullptr) : 0;
      p.max = p.hasMax ? std::strtod(max.c_str(), nullptr) : 0;
    }
    const std::regex entry("<Entry\\b[^>]*\\bvalue=\"([^\"]*)\"");
    for (auto e = std::sregex_iterator(body.begin(), body.end(), entry); e != std::sregex_iterator(); ++e)
    {
      p.entries.push_back(std::strtod((*e)[1].str().c_str(), nullptr));
    }
    if (std::regex_search(body, m, std::regex("<Documentation\\b[^>]*>([\\s\\S]*?)</Documentation>")))
    {
      p.documentation = std::regex_replace(m[1].str(), std::regex("\\s+"), " ");
    }
    properties[attribute(head, "name")] = p;
  }
  return properties;
}

bool isPropertyName(const char* name)
{
  return std::string(name).find(' ') == std::string::npos;
}
} // namespace

TEST(ParameterDomains, XmlMatchesCore)
{
  const auto xml = readXml();
  ASSERT_GE(xml.size(), 10u);
  int checked = 0;
  for (const auto& [name, p] : xml)
  {
    if (!p.hasRange && p.entries.empty())
    {
      continue; // booleans
    }
    const ParameterRule* rule = findParameterRule(name.c_str());
    ASSERT_NE(rule, nullptr) << name << " has a domain in the XML but no rule in Core";
    EXPECT_EQ(p.integer, rule->integer) << name;
    if (p.hasRange)
    {
      EXPECT_TRUE(p.hasMin) << name;
      EXPECT_EQ(p.min, rule->minimum) << name;
      EXPECT_EQ(p.hasMax, std::isfinite(rule->maximum)) << name << ": a max in the XML iff Core has one";
      if (p.hasMax)
      {
        EXPECT_EQ(p.max, rule->maximum) << name;
        // The documentation says the range the way Core's messages do, open ends included, but for a
        // range open below and closed above, said in words (helpRangeText).
        EXPECT_NE(p.documentation.find(helpRangeText(*rule)), std::string::npos)
          << name << ": the documentation should mention " << helpRangeText(*rule);
      }
    }
    else
    {
      // An enumeration: its values are exactly the integers of the rule.
      std::vector<double> expected;
      for (double v = rule->minimum; v <= rule->maximum; v += 1)
      {
        expected.push_back(v);
      }
      EXPECT_EQ(p.entries, expected) << name;
    }
    EXPECT_TRUE(checkParameter(name.c_str(), std::strtod(p.defaultValue.c_str(), nullptr)).ok())
      << name << ": the XML default " << p.defaultValue << " breaks Core's rule";
    ++checked;
  }
  // NumberOfFrames, Method, Basis, NumberOfNodes, NeighborhoodSize, E, nu, h, steps, iterations, the
  // frame cache's budget, the automatic model's tolerance
  EXPECT_EQ(checked, 12);
  // The other way round: every rule named after a property has its domain in the XML.
  for (const ParameterRule& rule : parameterRules())
  {
    if (isPropertyName(rule.name))
    {
      const auto it = xml.find(rule.name);
      ASSERT_NE(it, xml.end()) << rule.name << " is a Core rule but not an XML property";
      EXPECT_TRUE(it->second.hasRange || !it->second.entries.empty()) << rule.name << " has no domain";
    }
  }
}

// The Physical Temporal Interpolator passes Point Morph's properties to every segment: each of them
// with a Core rule has the same domain and a default that the rule accepts.
TEST(ParameterDomains, TemporalInterpolatorXmlMatchesCore)
{
  const auto xml = readXml(POINTMORPH_TEMPORAL_XML);
  int checked = 0;
  for (const auto& [name, p] : xml)
  {
    const ParameterRule* rule = findParameterRule(name.c_str());
    if (!rule)
    {
      EXPECT_TRUE(name == "DiscreteTimeStepInterval" || name == "ResampleFactor" || !p.hasRange)
        << name << " has a domain but is neither Point Morph's nor the interpolator's own";
      continue;
    }
    EXPECT_TRUE(p.hasRange && p.hasMin) << name;
    EXPECT_EQ(p.integer, rule->integer) << name;
    EXPECT_EQ(p.min, rule->minimum) << name;
    EXPECT_EQ(p.hasMax, std::isfinite(rule->maximum)) << name;
    if (p.hasMax)
    {
      EXPECT_EQ(p.max, rule->maximum) << name;
    }
    EXPECT_TRUE(checkParameter(name.c_str(), std::strtod(p.defaultValue.c_str(), nullptr)).ok()) << name;
    ++checked;
  }
  // NumberOfNodes, Tolerance, NeighborhoodSize, E, nu, h, steps, iterations
  EXPECT_EQ(checked, 8);
}

TEST(ParameterDomains, RulesAreEnforcedAtTheirBounds)
{
  for (const ParameterRule& rule : parameterRules())
  {
    const double below = rule.integer ? rule.minimum - 1 : std::nextafter(rule.minimum, -INFINITY);
    EXPECT_EQ(checkParameter(rule.name, rule.minimum).ok(), !rule.minimumExcluded) << rule.name;
    EXPECT_FALSE(checkParameter(rule.name, below).ok()) << rule.name;
    if (std::isfinite(rule.maximum))
    {
      const double above = rule.integer ? rule.maximum + 1 : std::nextafter(rule.maximum, INFINITY);
      EXPECT_EQ(checkParameter(rule.name, rule.maximum).ok(), !rule.maximumExcluded) << rule.name;
      EXPECT_FALSE(checkParameter(rule.name, above).ok()) << rule.name;
    }
    EXPECT_FALSE(checkParameter(rule.name, std::nan("")).ok()) << rule.name;
    if (rule.integer)
    {
      EXPECT_FALSE(checkParameter(rule.name, rule.minimum + 0.5).ok()) << rule.name;
    }
    const Status s = checkParameter(rule.name, below);
    EXPECT_EQ(s.message.find(rule.name), 0u) << s.message;
    EXPECT_NE(s.message.find(rangeText(rule)), std::string::npos) << s.message;
  }
  EXPECT_FALSE(checkParameter("NoSuchParameter", 1).ok());
  EXPECT_EQ(rangeText(*findParameterRule("PoissonRatio")), "(-1, 0.5)");
  EXPECT_EQ(rangeText(*findParameterRule("YoungsModulus")), "[1e-100, 1e100]");
  EXPECT_EQ(rangeText(*findParameterRule("NumberOfNodes")), "[0, inf)");
  // Several at once: each bad one named.
  const Status s = checkParameters({ { "PoissonRatio", 0.5 }, { "IncrementalSteps", 5 }, { "Method", 2 } });
  EXPECT_NE(s.message.find("PoissonRatio is 0.5"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("; Method is 2"), std::string::npos) << s.message;
  EXPECT_EQ(s.message.find("IncrementalSteps"), std::string::npos) << s.message;
}

TEST(ParameterDomains, CoreChecksUseTheTable)
{
  // checkSolverOptions / checkGeometryOptions accept each rule's bounds and reject one step beyond.
  SolverOptions s;
  s.incrementalSteps = 1000;
  EXPECT_TRUE(checkSolverOptions(s, 100).ok());
  s.incrementalSteps = 1001;
  EXPECT_NE(checkSolverOptions(s, 100).message.find("IncrementalSteps is 1001"), std::string::npos);
  s = SolverOptions();
  s.material.poissonRatio = -0.99;
  EXPECT_TRUE(checkSolverOptions(s, 100).ok());
  s.material.poissonRatio = 0.5;
  EXPECT_NE(checkSolverOptions(s, 100).message.find("PoissonRatio is 0.5"), std::string::npos);
  // Tolerance: 0 keeps Core's fixed continuation; negative, NaN or above 0.1 is an error naming it.
  s = SolverOptions();
  s.tolerance = 0.1;
  EXPECT_TRUE(checkSolverOptions(s, 100).ok());
  for (double bad : { -1e-3, std::nan(""), 0.2 })
  {
    s.tolerance = bad;
    EXPECT_NE(checkSolverOptions(s, 100).message.find("Tolerance is "), std::string::npos) << bad;
  }
  EXPECT_EQ(rangeText(*findParameterRule("Tolerance")), "(0, 0.1]");
  GeometryOptions g;
  g.neighborhoodSize = 256;
  EXPECT_TRUE(checkGeometryOptions(g, 300).ok());
  g.neighborhoodSize = 257;
  EXPECT_NE(checkGeometryOptions(g, 300).message.find("NeighborhoodSize is 257"), std::string::npos);
}

TEST(ParameterDomains, MessagesNameTheRealDefaults)
{
  // A stale "(10 is the default)" once survived a change of the default: the advice must name it.
  const SolverOptions s;
  const GeometryOptions g;
  const std::pair<const char*, int> defaults[] = { { "IncrementalSteps", s.incrementalSteps },
    { "IterationsPerStep", s.iterationsPerStep }, { "final iterations", s.finalIterations },
    { "frame iterations", s.frameIterations }, { "NeighborhoodSize", g.neighborhoodSize } };
  for (const auto& [name, value] : defaults)
  {
    const std::string advice = findParameterRule(name)->advice;
    EXPECT_NE(advice.find(std::to_string(value) + " is the default"), std::string::npos)
      << name << ": '" << advice << "' does not name the default " << value;
  }
}
