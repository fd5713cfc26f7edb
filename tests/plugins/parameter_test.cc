// SPDX-License-Identifier: MIT
// ResolveParameters and friends: defaults, unknown names, types, ranges, int -> double.
#include <gtest/gtest.h>

#include <string>

#include "formwork/error.h"
#include "formwork/parameter.h"

namespace formwork {
namespace {

std::vector<ParameterSpec> Specs() {
  ParameterSpec weight;
  weight.name = "weight";
  weight.type = ParameterType::kDouble;
  weight.default_value = 0.001;
  weight.minimum = 0.0;
  ParameterSpec iterations;
  iterations.name = "iterations";
  iterations.type = ParameterType::kInt;
  iterations.default_value = std::int64_t{10};
  iterations.minimum = 1.0;
  iterations.maximum = 100.0;
  ParameterSpec adaptive;
  adaptive.name = "adaptive";
  adaptive.type = ParameterType::kBool;
  adaptive.default_value = false;
  ParameterSpec mode;
  mode.name = "mode";
  mode.type = ParameterType::kString;
  mode.default_value = std::string("fast");
  return {weight, iterations, adaptive, mode};
}

// The message of the Error `call` throws, or "" if it does not throw.
template <typename Call>
std::string ErrorOf(Call call) {
  try {
    call();
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(ResolveParameters, FillsDefaults) {
  const ParameterValues values = ResolveParameters("energy.test", Specs(), {});
  ASSERT_EQ(values.size(), 4u);
  EXPECT_DOUBLE_EQ(GetDouble(values, "weight"), 0.001);
  EXPECT_EQ(GetInt(values, "iterations"), 10);
  EXPECT_FALSE(GetBool(values, "adaptive"));
  EXPECT_EQ(GetString(values, "mode"), "fast");
}

TEST(ResolveParameters, GivenValuesOverrideDefaults) {
  const ParameterValues values = ResolveParameters(
      "energy.test", Specs(),
      {{"weight", 2.5}, {"adaptive", true}, {"mode", std::string("exact")}});
  EXPECT_DOUBLE_EQ(GetDouble(values, "weight"), 2.5);
  EXPECT_TRUE(GetBool(values, "adaptive"));
  EXPECT_EQ(GetString(values, "mode"), "exact");
  EXPECT_EQ(GetInt(values, "iterations"), 10);
}

TEST(ResolveParameters, UnknownNameNamesOwnerAndParameter) {
  const std::string message =
      ErrorOf([] { ResolveParameters("energy.test", Specs(), {{"wieght", 1.0}}); });
  EXPECT_NE(message.find("energy.test"), std::string::npos) << message;
  EXPECT_NE(message.find("wieght"), std::string::npos) << message;
  EXPECT_NE(message.find("weight"), std::string::npos) << "lists the known names: " << message;
}

TEST(ResolveParameters, WrongTypeIsRejected) {
  const std::string message = ErrorOf(
      [] { ResolveParameters("energy.test", Specs(), {{"weight", std::string("heavy")}}); });
  EXPECT_NE(message.find("energy.test"), std::string::npos) << message;
  EXPECT_NE(message.find("'weight'"), std::string::npos) << message;
  EXPECT_NE(message.find("double"), std::string::npos) << message;
  // A double is not silently truncated to an int, and a bool is not a number.
  EXPECT_NE(ErrorOf([] { ResolveParameters("o", Specs(), {{"iterations", 2.5}}); }), "");
  EXPECT_NE(ErrorOf([] { ResolveParameters("o", Specs(), {{"weight", true}}); }), "");
}

TEST(ResolveParameters, OutOfRangeIsRejected) {
  const std::string below =
      ErrorOf([] { ResolveParameters("energy.test", Specs(), {{"weight", -0.5}}); });
  EXPECT_NE(below.find("'weight'"), std::string::npos) << below;
  EXPECT_NE(below.find("minimum"), std::string::npos) << below;
  const std::string above = ErrorOf(
      [] { ResolveParameters("energy.test", Specs(), {{"iterations", std::int64_t{101}}}); });
  EXPECT_NE(above.find("'iterations'"), std::string::npos) << above;
  EXPECT_NE(above.find("maximum 100"), std::string::npos) << above;
  // Bounds are inclusive.
  EXPECT_EQ(ErrorOf([] { ResolveParameters("o", Specs(), {{"iterations", std::int64_t{100}}}); }),
            "");
  EXPECT_EQ(ErrorOf([] { ResolveParameters("o", Specs(), {{"weight", 0.0}}); }), "");
  EXPECT_NE(ErrorOf([] {
              ResolveParameters("o", Specs(), {{"weight", std::numeric_limits<double>::quiet_NaN()}});
            }),
            "");
}

TEST(ResolveParameters, IntIsConvertedToDouble) {
  const ParameterValues values =
      ResolveParameters("energy.test", Specs(), {{"weight", std::int64_t{3}}});
  ASSERT_TRUE(std::holds_alternative<double>(values.at("weight")));
  EXPECT_DOUBLE_EQ(GetDouble(values, "weight"), 3.0);
  // The converted value is range checked too.
  EXPECT_NE(ErrorOf([] { ResolveParameters("o", Specs(), {{"weight", std::int64_t{-1}}}); }), "");
}

// A string parameter with a fixed set of words, as energy.conformal's "form".
ParameterSpec FormSpec() {
  ParameterSpec form;
  form.name = "form";
  form.type = ParameterType::kString;
  form.default_value = std::string("incircle");
  form.choices = {"incircle", "cotangent", "angle"};
  return form;
}

TEST(ResolveParameters, ChoicesAcceptEachDeclaredWord) {
  for (const std::string& word : FormSpec().choices) {
    const ParameterValues values = ResolveParameters("energy.conformal", {FormSpec()}, {{"form", word}});
    EXPECT_EQ(GetString(values, "form"), word);
  }
  EXPECT_EQ(GetString(ResolveParameters("energy.conformal", {FormSpec()}, {}), "form"), "incircle");
}

TEST(ResolveParameters, ChoicesRefuseOtherWordsInOneLine) {
  const std::string message = ErrorOf(
      [] { ResolveParameters("energy.conformal", {FormSpec()}, {{"form", std::string("Incircle")}}); });
  EXPECT_EQ(message,
            "energy.conformal: parameter 'form' = \"Incircle\" is not one of the choices "
            "\"incircle\", \"cotangent\" or \"angle\"");
  EXPECT_EQ(message.find('\n'), std::string::npos);
  // A free string parameter still takes any word.
  EXPECT_EQ(GetString(ResolveParameters("owner", Specs(), {{"mode", std::string("Incircle")}}), "mode"),
            "Incircle");
}

TEST(ResolveParameters, ChoicesCatchAPluginsBadDeclaration) {
  ParameterSpec form = FormSpec();
  form.default_value = std::string("harmonic");
  EXPECT_EQ(ErrorOf([&] { ResolveParameters("energy.mine", {form}, {}); }),
            "energy.mine: parameter 'form' = \"harmonic\" is not one of the choices \"incircle\", "
            "\"cotangent\" or \"angle\" (declared default)");
  ParameterSpec count;
  count.name = "count";
  count.type = ParameterType::kInt;
  count.default_value = std::int64_t{1};
  count.choices = {"1", "2"};
  EXPECT_EQ(ErrorOf([&] { ResolveParameters("energy.mine", {count}, {}); }),
            "energy.mine: parameter 'count' declares choices but is int; only string parameters take "
            "choices");
}

TEST(ParameterValues, TypedAccessChecksNameAndType) {
  const ParameterValues values = ResolveParameters("energy.test", Specs(), {});
  EXPECT_NE(ErrorOf([&] { GetDouble(values, "missing"); }).find("missing"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { GetInt(values, "weight"); }), "");
  EXPECT_NE(ErrorOf([&] { GetString(values, "adaptive"); }), "");
}

TEST(ParameterValues, TextForms) {
  EXPECT_EQ(ParameterValueToString(true), "true");
  EXPECT_EQ(ParameterValueToString(std::int64_t{-3}), "-3");
  EXPECT_EQ(ParameterValueToString(0.001), "0.001");
  EXPECT_EQ(ParameterValueToString(100.0), "100");
  EXPECT_EQ(ParameterValueToString(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(ParameterValueToString(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(ParameterValueToString(std::string("abc")), "abc");
  EXPECT_STREQ(ParameterTypeName(ParameterType::kDouble), "double");
  EXPECT_STREQ(ParameterTypeName(ParameterType::kInt), "int");
  EXPECT_STREQ(ParameterTypeName(ParameterType::kBool), "bool");
  EXPECT_STREQ(ParameterTypeName(ParameterType::kString), "string");
}

}  // namespace
}  // namespace formwork
