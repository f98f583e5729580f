#!/usr/bin/python3
"""Generates pronk's C++ message types from the ROS 2 interface packages in idl/.

Pipeline (the single source of truth are the .msg/.srv files):
  1. `rosidl translate --to idl` (Debian rosidl 3.3.1) -> <out>/idl/<pkg>/{msg,srv}/<Name>.idl,
     byte-identical to what a ROS 2 install ships under share/<pkg>/.
  2. Each .idl is wrapped in an include guard (rosidl IDL has none; fastddsgen fails on
     diamond includes such as builtin_interfaces/msg/Time.idl), and escaped quotes in comment
     strings become ' (fastddsgen 2.3 rejects them).
  3. `fastddsgen -cs -replace -typeros2` over all files, one run per group of packages without
     duplicate interface names (-cs: case-sensitive identifiers,
     -typeros2: registered names pkg::msg::dds_::Name_), then the flat output is moved into
     <out>/cpp/<pkg>/<msg|srv>/ so that the generated `#include "pkg/msg/Name.h"` resolve.
  4. A type registry (<out>/cpp/pronk_msgs_registry.cpp): for every message type its ROS name,
     DDS name, a TopicDataType factory, a CDR -> YAML printer and the ros2msg definition text
     (with dependencies, as rosbag2/MCAP store it).

Usage: pronk_idl_gen.py --out DIR --rosidl EXE --fastddsgen EXE PKG=SRCDIR [PKG=SRCDIR ...]
"""

import argparse
import os
import shutil
import subprocess
import sys

from rosidl_adapter.parser import parse_message_file, parse_service_file

PRIMITIVE_CPP = {
    "bool": "bool", "byte": "uint8_t", "char": "uint8_t", "float32": "float", "float64": "double",
    "int8": "int8_t", "uint8": "uint8_t", "int16": "int16_t", "uint16": "uint16_t",
    "int32": "int32_t", "uint32": "uint32_t", "int64": "int64_t", "uint64": "uint64_t",
    "string": "std::string",
}


def interface_files(pkg_dir):
    out = []
    for sub, ext in (("msg", ".msg"), ("srv", ".srv")):
        d = os.path.join(pkg_dir, sub)
        if os.path.isdir(d):
            out += [(sub, f[: -len(ext)]) for f in sorted(os.listdir(d)) if f.endswith(ext)]
    return out


def run(cmd, **kw):
    res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)
    if res.returncode != 0:
        sys.stderr.write(res.stdout)
        sys.exit("pronk_idl_gen: command failed: " + " ".join(cmd))
    return res.stdout


class Struct:
    """One generated C++ struct (a message, or a service request/response)."""

    def __init__(self, pkg, sub, name, fields, ros_name, msg_text):
        self.pkg, self.sub, self.name, self.fields = pkg, sub, name, fields
        self.ros_name, self.msg_text = ros_name, msg_text

    @property
    def cpp(self):
        return f"{self.pkg}::{self.sub}::{self.name}"

    @property
    def dds(self):
        return f"{self.pkg}::{self.sub}::dds_::{self.name}_"


def printer_body(s):
    lines = []
    for f in s.fields:
        t = f.type
        acc = f"m.{f.name}()"
        if t.is_primitive_type():
            if t.is_array:
                lines.append(f'  os << ind << "{f.name}: "; printSeq(os, {acc}); os << "\\n";')
            else:
                lines.append(f'  os << ind << "{f.name}: "; printValue(os, {acc}); os << "\\n";')
        else:
            cpp = f"{t.pkg_name}::msg::{t.type}"
            if t.is_array:
                lines.append(f'  os << ind << "{f.name}:"; if ({acc}.empty()) os << " []"; os << "\\n";')
                lines.append(f"  for (const auto& e : {acc}) {{ os << ind << \"-\\n\"; "
                             f"printYaml(os, e, indent + 2); }}")
            else:
                lines.append(f'  os << ind << "{f.name}:\\n"; printYaml(os, {acc}, indent + 2);')
    if not s.fields:
        lines.append('  os << ind << "structure_needs_at_least_one_member: "'
                     ' << static_cast<int>(m.structure_needs_at_least_one_member()) << "\\n";')
    return "\n".join(lines)


def fill_body(s):
    lines = []
    for f in s.fields:
        t = f.type
        acc = f"m.{f.name}()"
        if t.is_primitive_type():
            cpp = PRIMITIVE_CPP[t.type] if not t.type.startswith("string") else "std::string"
            if t.type == "bool":
                val = "((k++ % 2) == 0)"
            elif t.type in ("float32", "float64"):
                val = f"static_cast<{cpp}>(0.25 + static_cast<double>(k++))"
            elif t.type == "string":
                val = 'std::string("s") + std::to_string(k++)'
            else:
                val = f"static_cast<{cpp}>(1 + (k++ % 100))"
            if t.is_array:
                if t.array_size is None or t.is_upper_bound:
                    lines.append(f"  {acc}.resize(1 + k % 3);")
                lines.append(f"  for (std::size_t i = 0; i < {acc}.size(); ++i) {acc}[i] = {val};")
            else:
                lines.append(f"  m.{f.name}({val});")
        else:
            if t.is_array:
                if t.array_size is None or t.is_upper_bound:
                    lines.append(f"  {acc}.resize(1 + k % 3);")
                lines.append(f"  for (auto& e : {acc}) fillSample(e, k);")
            else:
                lines.append(f"  fillSample({acc}, k);")
    if not s.fields:
        lines.append("  (void)m;\n  ++k;")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--rosidl", required=True)
    ap.add_argument("--fastddsgen", required=True)
    ap.add_argument("packages", nargs="+")
    a = ap.parse_args()

    out = os.path.abspath(a.out)
    idl_root = os.path.join(out, "idl")
    cpp_root = os.path.join(out, "cpp")
    flat = os.path.join(out, "fastddsgen_flat")
    for d in (idl_root, cpp_root, flat):
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)

    pkgs = []
    for spec in a.packages:
        name, src = spec.split("=", 1)
        pkgs.append((name, os.path.abspath(src)))

    # 1 + 2: translate and guard
    idl_files = []
    for name, src in pkgs:
        files = interface_files(src)
        if not files:
            sys.exit(f"pronk_idl_gen: package {name} has no interfaces")
        args = [f"{src}:{sub}/{n}.{sub}" for sub, n in files]
        run([a.rosidl, "translate", "--to", "idl", "-o", os.path.join(idl_root, name), name] + args,
            cwd=out)
        for sub, n in files:
            p = os.path.join(idl_root, name, sub, n + ".idl")
            guard = f"{name}_{sub}_{n}_IDL".upper()
            with open(p) as fh:
                # fastddsgen 2.3 cannot parse an escaped quote in a string literal (the
                # <a href=\"...\"> of geometry_msgs/TransformStamped's comment): make it a '
                text = fh.read().replace('\\"', "'")
            with open(p, "w") as fh:
                fh.write(f"#ifndef {guard}\n#define {guard}\n{text}#endif  // {guard}\n")
            idl_files.append((name, sub, n, p))

    # 3: fastddsgen, then relocate. Its output is flat (Name.h, not pkg/msg/Name.h), so packages
    # are grouped such that no interface name occurs twice in a group (sensor_msgs/JointState
    # and pronk_msgs/JointState go to different runs); one JVM start per group.
    groups = []  # [(set of names, [idl entries])]
    for name, _ in pkgs:
        entries = [e for e in idl_files if e[0] == name]
        names = {e[2] for e in entries}
        for used, members in groups:
            if not used & names:
                used |= names
                members.extend(entries)
                break
        else:
            groups.append((set(names), list(entries)))
    for _, members in groups:
        os.makedirs(flat, exist_ok=True)
        run([a.fastddsgen, "-cs", "-replace", "-typeros2", "-I", idl_root, "-d", flat]
            + [p for _, _, _, p in members])
        for name, sub, n, _ in members:
            dst = os.path.join(cpp_root, name, sub)
            os.makedirs(dst, exist_ok=True)
            for suffix in (".h", ".cxx", "PubSubTypes.h", "PubSubTypes.cxx"):
                shutil.move(os.path.join(flat, n + suffix), os.path.join(dst, n + suffix))
        shutil.rmtree(flat)

    # 4: registry
    structs = []
    texts = {}
    deps = {}
    for name, src in pkgs:
        for sub, n in interface_files(src):
            path = os.path.join(src, sub, f"{n}.{sub}")
            with open(path) as fh:
                text = fh.read()
            if sub == "msg":
                spec = parse_message_file(name, path)
                ros = f"{name}/msg/{n}"
                texts[ros] = text
                deps[ros] = [f"{f.type.pkg_name}/msg/{f.type.type}" for f in spec.fields
                             if not f.type.is_primitive_type()]
                structs.append(Struct(name, "msg", n, spec.fields, ros, None))
            else:
                spec = parse_service_file(name, path)
                req, _, resp = text.partition("\n---")
                for part, msg, ptext in (("Request", spec.request, req), ("Response", spec.response, resp)):
                    ros = f"{name}/srv/{n}_{part}"
                    texts[ros] = ptext.lstrip("\n")
                    deps[ros] = [f"{f.type.pkg_name}/msg/{f.type.type}" for f in msg.fields
                                 if not f.type.is_primitive_type()]
                    structs.append(Struct(name, "srv", f"{n}_{part}", msg.fields, ros, None))

    def full_definition(ros):
        seen, order = set(), []

        def walk(r):
            for d in deps.get(r, []):
                if d not in seen:
                    seen.add(d)
                    order.append(d)
                    walk(d)
        walk(ros)
        body = texts[ros]
        for d in order:
            pkg, _, typ = d.split("/")
            body += "\n" + "=" * 80 + f"\nMSG: {pkg}/{typ}\n" + texts[d]
        return body

    for s in structs:
        s.msg_text = full_definition(s.ros_name)

    def cstr(text):
        return "R\"pronkdef(" + text + ")pronkdef\""

    includes = sorted({f'#include "{s.pkg}/{s.sub}/{s.name.split("_")[0] if s.sub == "srv" else s.name}PubSubTypes.h"'
                       for s in structs})
    decls = "\n".join(f"void printYaml(std::ostream& os, const {s.cpp}& m, int indent);\n"
                      f"void fillSample({s.cpp}& m, uint64_t& k);" for s in structs)
    defs = "\n\n".join(
        f"void printYaml(std::ostream& os, const {s.cpp}& m, int indent) {{\n"
        f"  const std::string ind(static_cast<std::size_t>(indent), ' ');\n{printer_body(s)}\n}}"
        for s in structs)
    defs += "\n\n" + "\n\n".join(
        f"void fillSample({s.cpp}& m, uint64_t& k) {{\n{fill_body(s)}\n}}" for s in structs)
    entries = ",\n".join(
        f"    detail::makeInfo<{s.cpp}, {s.cpp}PubSubType>(\"{s.ros_name}\", \"{s.dds}\", {cstr(s.msg_text)})"
        for s in structs)
    src = f"""// Generated by idl/cmake/pronk_idl_gen.py. Do not edit.
#include <cstdint>
#include <ostream>
#include <string>

{chr(10).join(includes)}

namespace pronk::msgs::detail {{
{decls}
}}  // namespace pronk::msgs::detail

#include "pronk/msgs/yaml_print.hpp"

namespace pronk::msgs {{
namespace detail {{

{defs}
}}  // namespace detail

namespace {{
std::vector<TypeInfo> buildRegistry() {{
  return {{
{entries}
  }};
}}
}}  // namespace

const std::vector<TypeInfo>& allTypes() {{
  static const std::vector<TypeInfo> types = buildRegistry();
  return types;
}}
}}  // namespace pronk::msgs
"""
    with open(os.path.join(cpp_root, "pronk_msgs_registry.cpp"), "w") as fh:
        fh.write(src)

    # 5: all.hpp with MsgTraits / SrvTraits
    traits = "\n".join(
        f"template <>\nstruct MsgTraits<{s.cpp}> {{\n  using PubSubType = {s.cpp}PubSubType;\n"
        f"  static constexpr const char* kRosName = \"{s.ros_name}\";\n"
        f"  static constexpr const char* kDdsName = \"{s.dds}\";\n}};" for s in structs)
    srvs = []
    for name, src_dir in pkgs:
        for sub, n in interface_files(src_dir):
            if sub == "srv":
                srvs.append(
                    f"/// Tag type of service {name}/srv/{n}.\nstruct {n} {{\n"
                    f"  using Request = {name}::srv::{n}_Request;\n"
                    f"  using Response = {name}::srv::{n}_Response;\n"
                    f"  static constexpr const char* kRosName = \"{name}/srv/{n}\";\n}};")
    hdr = f"""// Generated by idl/cmake/pronk_idl_gen.py. Do not edit.
// Every pronk message type plus MsgTraits / SrvTraits (see pronk/msgs/traits.hpp).
#pragma once

#include "pronk/msgs/traits.hpp"

{chr(10).join(includes)}

namespace pronk::msgs {{
{traits}

}}  // namespace pronk::msgs

/// X-macro over every generated struct (messages and service parts): X(cpp_type)
#define PRONK_MSGS_FOR_EACH_TYPE(X) {" ".join(f"X({s.cpp})" for s in structs)}

/// Service tags for pronk::services::Service / Client (Request, Response, kRosName).
namespace pronk::srv {{
{chr(10).join(srvs)}
}}  // namespace pronk::srv
"""
    os.makedirs(os.path.join(cpp_root, "pronk", "msgs"), exist_ok=True)
    with open(os.path.join(cpp_root, "pronk", "msgs", "all.hpp"), "w") as fh:
        fh.write(hdr)


if __name__ == "__main__":
    main()
