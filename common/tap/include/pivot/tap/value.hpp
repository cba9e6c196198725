#pragma once
// A decoded sample: a tree of scalars, lists and objects (member order kept), printed as one
// JSON object per sample (`pivot tap echo`) or flattened to CSV columns (`pivot tap export`).
#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace pivot::tap {

struct Value {
  struct Field;  // (name, value); complete below
  struct List {
    std::vector<Value> items;
  };
  struct Object {
    std::vector<Field> fields;
  };
  std::variant<std::monostate, bool, std::int64_t, std::uint64_t, double, std::string, List, Object> v;
};

struct Value::Field {
  Field(std::string name, Value value) : first(std::move(name)), second(std::move(value)) {}
  std::string first;
  Value second;
};

// JSON text; non-finite numbers become the strings "nan", "inf", "-inf".
std::string to_json(const Value& v);
// Columns "a.b[2].c" -> text, in member order.
void flatten(const Value& v, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out);

}  // namespace pivot::tap
