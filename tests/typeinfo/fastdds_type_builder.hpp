// Internal to fastdds_typeinfo.cpp: Fast DDS 2.9 DynamicTypes built from complete struct type objects that
// the type lookup service answered with, and the type identifiers still to ask for. Main thread only.
#pragma once

#include <fastrtps/types/DynamicTypeBuilderFactory.h>
#include <fastrtps/types/DynamicTypeBuilderPtr.h>
#include <fastrtps/types/TypeObject.h>

#include <string>
#include <utility>
#include <vector>

namespace typeinfo::fastdds {

namespace t = eprosima::fastrtps::types;

// The complete struct type objects answered so far, by type identifier.
using Known = std::vector<std::pair<t::TypeIdentifier, t::TypeObject>>;
inline const t::TypeObject* find(const Known& known, const t::TypeIdentifier& id) {
  for (const auto& [k, object] : known)
    if (k == id) return &object;
  return nullptr;
}
inline const t::TypeIdentifier* elementOf(const t::TypeIdentifier& id) {
  if (id._d() == t::TI_PLAIN_SEQUENCE_SMALL) return id.seq_sdefn().element_identifier();
  if (id._d() == t::TI_PLAIN_SEQUENCE_LARGE) return id.seq_ldefn().element_identifier();
  return nullptr;
}
// The complete type identifiers that the members of struct `object` refer to (directly or as a sequence's
// elements), and theirs in turn, that `known` has no type object for yet.
inline t::TypeIdentifierSeq missingDependencies(const t::TypeObject& object, const Known& known) {
  t::TypeIdentifierSeq missing;
  for (const auto& member : object.complete().struct_type().member_seq()) {
    const t::TypeIdentifier* id = &member.common().member_type_id();
    if (const t::TypeIdentifier* element = elementOf(*id)) id = element;
    if (id->_d() != t::EK_COMPLETE) continue;
    if (const t::TypeObject* dependency = find(known, *id)) {
      for (const auto& more : missingDependencies(*dependency, known)) missing.push_back(more);
    } else {
      missing.push_back(*id);
    }
  }
  return missing;
}

// The DynamicType of type identifier `id` (a primitive, a bounded string, a plain sequence or a complete
// struct of `known`), built member by member with DynamicTypeBuilderFactory. (Not with
// TypeObjectFactory::build_dynamic_type: Fast DDS 2.9.1 crashes there on a sequence of a struct that it
// learnt from the type lookup service, whose minimal identifier it does not have.) Null when unsupported.
inline t::DynamicType_ptr typeOf(const t::TypeIdentifier& id, const Known& known);
inline t::DynamicType_ptr structOf(const std::string& name, const t::TypeObject& object, const Known& known) {
  auto* builders = t::DynamicTypeBuilderFactory::get_instance();
  t::DynamicTypeBuilder_ptr builder(builders->create_struct_builder());
  builder->set_name(name);
  t::MemberId next = 0;
  for (const auto& member : object.complete().struct_type().member_seq()) {
    t::DynamicType_ptr type = typeOf(member.common().member_type_id(), known);
    if (!type) return t::DynamicType_ptr(nullptr);
    const t::MemberId id = next++;
    builder->add_member(id, member.detail().name(), type);
    if (member.common().member_flags().IS_KEY())
      builder->apply_annotation_to_member(id, t::ANNOTATION_KEY_ID, "value", "true");
  }
  return builder->build();
}
inline t::DynamicType_ptr typeOf(const t::TypeIdentifier& id, const Known& known) {
  auto* f = t::DynamicTypeBuilderFactory::get_instance();
  switch (id._d()) {
    case t::TK_BOOLEAN:
      return f->create_bool_type();
    case t::TK_BYTE:
      return f->create_byte_type();
    case t::TK_CHAR8:
      return f->create_char8_type();
    case t::TK_INT16:
      return f->create_int16_type();
    case t::TK_UINT16:
      return f->create_uint16_type();
    case t::TK_INT32:
      return f->create_int32_type();
    case t::TK_UINT32:
      return f->create_uint32_type();
    case t::TK_INT64:
      return f->create_int64_type();
    case t::TK_UINT64:
      return f->create_uint64_type();
    case t::TK_FLOAT32:
      return f->create_float32_type();
    case t::TK_FLOAT64:
      return f->create_float64_type();
    case t::TI_STRING8_SMALL:
      return f->create_string_type(id.string_sdefn().bound());
    case t::TI_STRING8_LARGE:
      return f->create_string_type(id.string_ldefn().bound());
    case t::TI_PLAIN_SEQUENCE_SMALL:
    case t::TI_PLAIN_SEQUENCE_LARGE: {
      t::DynamicType_ptr element = typeOf(*elementOf(id), known);
      if (!element) return element;
      const uint32_t bound =
          id._d() == t::TI_PLAIN_SEQUENCE_SMALL ? id.seq_sdefn().bound() : id.seq_ldefn().bound();
      t::DynamicTypeBuilder_ptr sequence(f->create_sequence_builder(element, bound));
      return sequence->build();
    }
    case t::EK_COMPLETE: {
      const t::TypeObject* object = find(known, id);
      if (object == nullptr || object->complete()._d() != t::TK_STRUCTURE) return t::DynamicType_ptr(nullptr);
      return structOf(object->complete().struct_type().header().detail().type_name(), *object, known);
    }
    default:
      return t::DynamicType_ptr(nullptr);
  }
}

}  // namespace typeinfo::fastdds
