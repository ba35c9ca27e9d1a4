#include "mesh/cad_reader.h"

// OpenCASCADE's switch for OCC_CATCH_SIGNALS (Standard_ErrorHandler.hxx): a fault in its code
// becomes a C++ exception at the nearest OCC_CATCH_SIGNALS (readFile, transferShapes below).
#define OCC_CONVERT_SIGNALS

#include <BRepAdaptor_Curve.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <HeaderSection_FileName.hxx>
#include <HeaderSection_FileSchema.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <Message_PrinterOStream.hxx>
#include <OSD.hxx>
#include <STEPConstruct_UnitContext.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_ErrorHandler.hxx>
#include <Standard_Failure.hxx>
#include <StepBasic_Product.hxx>
#include <StepBasic_ProductDefinition.hxx>
#include <StepBasic_ProductDefinitionFormation.hxx>
#include <StepData_StepModel.hxx>
#include <StepGeom_GeomRepContextAndGlobUnitAssCtxAndGlobUncertaintyAssCtx.hxx>
#include <StepGeom_GeometricRepresentationContextAndGlobalUnitAssignedContext.hxx>
#include <StepRepr_GlobalUnitAssignedContext.hxx>
#include <StepRepr_RepresentationItem.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TransferBRep.hxx>
#include <Transfer_TransientProcess.hxx>
#include <UnitsMethods.hxx>
#include <XSControl_TransferReader.hxx>
#include <XSControl_WorkSession.hxx>

#include <signal.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {
namespace fs = std::filesystem;

namespace {

// OpenCASCADE 7.6 dereferences null handles while it makes shapes of some damaged STEP and
// IGES files, and recurses without end on a STEP edge that refers to itself (found by fuzzing;
// fuzz/upstream/). Its own remedy is OSD::SetSignal, which turns such a fault into an exception
// (OSD_SIGSEGV, a Standard_Failure) thrown at the nearest OCC_CATCH_SIGNALS. A runaway
// recursion faults with no stack left for the handler, so the handler runs on a stack of its
// own (sigaltstack, SA_ONSTACK). The handlers are set only while OpenCASCADE reads, and only
// for the fault signals: the stop signals (SIGINT, SIGTERM, SIGHUP) stay sdfdem's.
class FaultsAsExceptions {
  public:
    FaultsAsExceptions() : handlerStack_(kHandlerStackBytes) {
        for (std::size_t k = 0; k < kSignals.size(); ++k)
            sigaction(kSignals[k], nullptr, &saved_[k]);
        stack_t own{};
        own.ss_sp = handlerStack_.data();
        own.ss_size = handlerStack_.size();
        sigaltstack(&own, &savedStack_);
        OSD::SetSignal(OSD_SignalMode_Set, /*theFloatingSignal=*/false);
        for (int s : {SIGSEGV, SIGBUS}) {
            struct sigaction a {};
            sigaction(s, nullptr, &a);
            a.sa_flags |= SA_ONSTACK;
            sigaction(s, &a, nullptr);
        }
        for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) restoreOne(s);
    }
    ~FaultsAsExceptions() {
        for (std::size_t k = 0; k < kSignals.size(); ++k)
            sigaction(kSignals[k], &saved_[k], nullptr);
        sigaltstack(&savedStack_, nullptr);
    }
    FaultsAsExceptions(const FaultsAsExceptions&) = delete;
    FaultsAsExceptions& operator=(const FaultsAsExceptions&) = delete;

  private:
    static constexpr std::size_t kHandlerStackBytes = 1 << 18;
    static constexpr std::array<int, 9> kSignals = {SIGSEGV, SIGBUS,  SIGFPE, SIGILL, SIGABRT,
                                                    SIGINT,  SIGTERM, SIGHUP, SIGQUIT};
    void restoreOne(int signal) {
        for (std::size_t k = 0; k < kSignals.size(); ++k)
            if (kSignals[k] == signal) sigaction(signal, &saved_[k], nullptr);
    }
    std::vector<char> handlerStack_;
    stack_t savedStack_{};
    std::array<struct sigaction, kSignals.size()> saved_{};
};

// reader.ReadFile(path), with a fault inside OpenCASCADE reported as a Standard_Failure.
template <class Reader>
IFSelect_ReturnStatus readFile(Reader& reader, const fs::path& path) {
    const FaultsAsExceptions guard;
    OCC_CATCH_SIGNALS
    return reader.ReadFile(path.c_str());
}

// reader.TransferRoots(), with a fault inside OpenCASCADE reported as a Standard_Failure.
template <class Reader>
void transferShapes(Reader& reader) {
    const FaultsAsExceptions guard;
    OCC_CATCH_SIGNALS
    reader.TransferRoots();
}

// OpenCASCADE reports through a global messenger that prints to stdout. mesh2sdf's stdout is
// its report, so the messages are collected instead, and the failures among them quoted when a
// file cannot be read.
class CollectingPrinter : public Message_Printer {
  public:
    void clear() { messages_.clear(); }
    const std::vector<std::string>& messages() const { return messages_; }

  protected:
    void send(const TCollection_AsciiString& text, const Message_Gravity gravity) const override {
        if (gravity < Message_Alarm || messages_.size() >= 5) return;
        // "**** ERR StepFile : Undefined Parsing: Line 8: ...    ****" → "Line 8: ..."
        std::string s = text.ToCString();
        auto noise = [](char c) { return std::isspace(static_cast<unsigned char>(c)) || c == '*'; };
        while (!s.empty() && noise(s.back())) s.pop_back();
        while (!s.empty() && noise(s.front())) s.erase(s.begin());
        for (const char* prefix : {"ERR StepFile : ", "Undefined Parsing: "})
            if (s.rfind(prefix, 0) == 0) s.erase(0, std::string(prefix).size());
        if (!s.empty()) messages_.push_back(s);
    }

  private:
    mutable std::vector<std::string> messages_;
};

// The readers share global state (Interface_Static parameters, the messenger): one at a time.
std::mutex& readerMutex() {
    static std::mutex m;
    return m;
}

CollectingPrinter& occtMessages() {
    static Handle(CollectingPrinter) printer = [] {
        Handle(CollectingPrinter) p = new CollectingPrinter();
        const Handle(Message_Messenger)& messenger = Message::DefaultMessenger();
        messenger->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
        messenger->AddPrinter(p);
        STEPControl_Controller::Init();
        IGESControl_Controller::Init();
        return p;
    }();
    return *printer;
}

std::string quoted(const std::vector<std::string>& messages) {
    std::string s;
    for (std::size_t i = 0; i < messages.size() && i < 3; ++i) s += (i ? "; " : ": ") + messages[i];
    return s;
}

std::string text(const Handle(TCollection_HAsciiString) & s) {
    return s.IsNull() ? std::string() : std::string(s->ToCString());
}

std::string fileTail(const fs::path& path, std::size_t bytes) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const auto size = static_cast<std::size_t>(in.tellg());
    const std::size_t from = size > bytes ? size - bytes : 0;
    in.seekg(static_cast<std::streamoff>(from));
    std::string tail(size - from, '\0');
    in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
    return tail;
}

std::string upper(std::string s) {
    for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

// A STEP exchange file ends with END-ISO-10303-21; — an export or download cut short does not.
void checkStepComplete(const fs::path& path) {
    if (upper(fileTail(path, 4096)).find("END-ISO-10303-21;") != std::string::npos) return;
    throw FileError(
        fmt::format("'{}' is a truncated STEP file: it ends after {} bytes without the closing "
                    "END-ISO-10303-21; of a complete exchange file",
                    path.string(), fs::file_size(path)),
        "the file was cut short (an interrupted export, copy or download): export it again");
}

// The last record of a fixed-format IGES file is the terminate section (column 73 'T').
void checkIgesComplete(const fs::path& path) {
    std::string tail = fileTail(path, 1024);
    while (!tail.empty() && std::isspace(static_cast<unsigned char>(tail.back()))) tail.pop_back();
    const std::size_t lineStart = tail.find_last_of("\r\n");
    const std::string last = tail.substr(lineStart == std::string::npos ? 0 : lineStart + 1);
    if (last.size() >= 73 && last[72] == 'T') return;
    throw FileError(
        fmt::format("'{}' is a truncated IGES file: its last record is not the terminate section "
                    "(column 73 'T') that ends a complete file",
                    path.string()),
        "the file was cut short (an interrupted export, copy or download): export it again");
}

void addUnit(CadModel& model, double mm) {
    if (!(mm > 0) || !std::isfinite(mm)) return;
    for (double u : model.unitsMm)
        if (std::abs(u - mm) <= 1e-9 * mm) return;
    model.unitsMm.push_back(mm);
}

// The length unit of every representation context in the file. The file also holds units that
// only define others (INCH is 25.4 of a MILLI METRE entity): those are not contexts' units.
void readStepUnits(const Handle(StepData_StepModel) & model, CadModel& out) {
    for (Standard_Integer i = 1; i <= model->NbEntities(); ++i) {
        const Handle(Standard_Transient)& e = model->Value(i);
        Handle(StepRepr_GlobalUnitAssignedContext) units;
        if (auto a = Handle(
                StepGeom_GeomRepContextAndGlobUnitAssCtxAndGlobUncertaintyAssCtx)::DownCast(e);
            !a.IsNull())
            units = a->GlobalUnitAssignedContext();
        else if (auto b =
                     Handle(StepGeom_GeometricRepresentationContextAndGlobalUnitAssignedContext)::
                         DownCast(e);
                 !b.IsNull())
            units = b->GlobalUnitAssignedContext();
        else
            units = Handle(StepRepr_GlobalUnitAssignedContext)::DownCast(e);
        if (units.IsNull()) continue;
        STEPConstruct_UnitContext context;
        context.ComputeFactors(units);
        if (context.LengthDone()) addUnit(out, context.LengthFactor());
    }
}

using NameMap = std::map<const TopoDS_TShape*, std::string>;

// Solids and shells of a transferred shape, by their TShape (shared by every located instance).
void bodyShapesOf(const TopoDS_Shape& shape, std::vector<const TopoDS_TShape*>& out) {
    for (TopExp_Explorer e(shape, TopAbs_SOLID); e.More(); e.Next())
        out.push_back(e.Current().TShape().get());
    for (TopExp_Explorer e(shape, TopAbs_SHELL, TopAbs_SOLID); e.More(); e.Next())
        out.push_back(e.Current().TShape().get());
}

// Names from the transfer: the product that holds each body (the innermost one of an
// assembly), and the B-rep item's own name.
void readStepNames(const STEPControl_Reader& reader, NameMap& products, NameMap& items) {
    const Handle(Transfer_TransientProcess) tp = reader.WS()->TransferReader()->TransientProcess();
    const Handle(StepData_StepModel) model = reader.StepModel();
    std::vector<std::pair<std::string, std::vector<const TopoDS_TShape*>>> byProduct;
    for (Standard_Integer i = 1; i <= model->NbEntities(); ++i) {
        const Handle(Standard_Transient)& e = model->Value(i);
        if (auto pd = Handle(StepBasic_ProductDefinition)::DownCast(e); !pd.IsNull()) {
            const TopoDS_Shape shape = TransferBRep::ShapeResult(tp, pd);
            if (shape.IsNull() || pd->Formation().IsNull() || pd->Formation()->OfProduct().IsNull())
                continue;
            const Handle(StepBasic_Product) product = pd->Formation()->OfProduct();
            std::string name = text(product->Name());
            if (name.empty()) name = text(product->Id());
            std::vector<const TopoDS_TShape*> shapes;
            bodyShapesOf(shape, shapes);
            if (!name.empty() && !shapes.empty()) byProduct.emplace_back(name, std::move(shapes));
        } else if (auto item = Handle(StepRepr_RepresentationItem)::DownCast(e); !item.IsNull()) {
            const std::string name = text(item->Name());
            if (name.empty()) continue;
            const TopoDS_Shape shape = TransferBRep::ShapeResult(tp, item);
            if (shape.IsNull() || shape.ShapeType() > TopAbs_SHELL) continue;
            std::vector<const TopoDS_TShape*> shapes;
            bodyShapesOf(shape, shapes);
            if (shape.ShapeType() == TopAbs_SHELL || shape.ShapeType() == TopAbs_SOLID)
                shapes.push_back(shape.TShape().get());
            for (const auto* t : shapes) items.emplace(t, name);
        }
    }
    // Largest products (assemblies) first, so that the innermost product's name wins.
    std::stable_sort(byProduct.begin(), byProduct.end(), [](const auto& a, const auto& b) {
        return a.second.size() > b.second.size();
    });
    for (const auto& [name, shapes] : byProduct)
        for (const auto* t : shapes) products[t] = name;
}

void collectBodies(const TopoDS_Shape& shape, const NameMap& products, const NameMap& items,
                   CadModel& out) {
    auto add = [&](const TopoDS_Shape& s, const char* kind) {
        CadModelBody b;
        b.shape = s;
        b.kind = kind;
        const TopoDS_TShape* t = s.TShape().get();
        if (auto it = items.find(t); it != items.end()) b.itemName = it->second;
        if (auto it = products.find(t); it != products.end()) b.name = it->second;
        if (b.name.empty()) b.name = b.itemName;
        out.bodies.push_back(std::move(b));
    };
    for (TopExp_Explorer e(shape, TopAbs_SOLID); e.More(); e.Next()) add(e.Current(), "solid");
    for (TopExp_Explorer e(shape, TopAbs_SHELL, TopAbs_SOLID); e.More(); e.Next())
        add(e.Current(), "shell");
    BRep_Builder builder;
    TopoDS_Compound loose;
    builder.MakeCompound(loose);
    std::size_t looseFaces = 0;
    for (TopExp_Explorer e(shape, TopAbs_FACE, TopAbs_SHELL); e.More(); e.Next()) {
        builder.Add(loose, e.Current());
        ++looseFaces;
    }
    if (looseFaces > 0) add(loose, "faces");
    for (TopExp_Explorer e(shape, TopAbs_EDGE, TopAbs_FACE); e.More(); e.Next()) ++out.curves;
}

CadModel readStep(const fs::path& path) {
    checkStepComplete(path);
    CadModel out;
    STEPControl_Reader reader;
    const IFSelect_ReturnStatus status = readFile(reader, path);
    if (status != IFSelect_RetDone) {
        throw FileError(fmt::format("'{}' could not be parsed as STEP{}", path.string(),
                                    quoted(occtMessages().messages())),
                        "check that the file is a complete STEP exchange file (ISO 10303-21); "
                        "export it again from its CAD tool");
    }
    reader.SetSystemLengthUnit(1.0);  // the model's target unit, in millimetres
    const Handle(StepData_StepModel) model = reader.StepModel();
    // HeaderEntity() throws for an entity the header lacks.
    if (model->HasHeaderEntity(STANDARD_TYPE(HeaderSection_FileSchema))) {
        const auto schema = Handle(HeaderSection_FileSchema)::DownCast(
            model->HeaderEntity(STANDARD_TYPE(HeaderSection_FileSchema)));
        if (!schema.IsNull() && schema->NbSchemaIdentifiers() > 0)
            out.schema = text(schema->SchemaIdentifiersValue(1));
    }
    if (model->HasHeaderEntity(STANDARD_TYPE(HeaderSection_FileName))) {
        const auto name = Handle(HeaderSection_FileName)::DownCast(
            model->HeaderEntity(STANDARD_TYPE(HeaderSection_FileName)));
        if (!name.IsNull()) out.originatingSystem = text(name->OriginatingSystem());
    }
    if (const std::size_t brace = out.schema.find('{'); brace != std::string::npos) {
        out.schema.resize(brace);
        while (!out.schema.empty() && out.schema.back() == ' ') out.schema.pop_back();
    }
    readStepUnits(model, out);
    if (reader.NbRootsForTransfer() == 0) {
        throw InputError(fmt::format("'{}' is STEP ({} entities) but holds no shape: no product "
                                     "with a shape representation",
                                     path.string(), model->NbEntities()),
                         "export the part's solid (or surfaces) from its CAD tool");
    }
    transferShapes(reader);
    const TopoDS_Shape shape = reader.OneShape();
    if (shape.IsNull()) {
        throw InputError(
            fmt::format("'{}': no shape could be made of the STEP file's {} roots{}", path.string(),
                        reader.NbRootsForTransfer(), quoted(occtMessages().messages())),
            "export the part's solid (or surfaces) from its CAD tool");
    }
    NameMap products, items;
    readStepNames(reader, products, items);
    collectBodies(shape, products, items, out);
    return out;
}

CadModel readIges(const fs::path& path) {
    checkIgesComplete(path);
    CadModel out;
    IGESControl_Reader reader;
    const IFSelect_ReturnStatus status = readFile(reader, path);
    if (status != IFSelect_RetDone) {
        throw FileError(fmt::format("'{}' could not be parsed as IGES{}", path.string(),
                                    quoted(occtMessages().messages())),
                        "check that the file is a complete fixed-format IGES file; export it "
                        "again from its CAD tool");
    }
    const Handle(IGESData_IGESModel) model = reader.IGESModel();
    const IGESData_GlobalSection& global = model->GlobalSection();
    // The global section's version flag (IGES 5.3, section 2.2.4.3).
    static const char* const versions[] = {"",
                                           "1.0",
                                           "ANSI Y14.26M-1981",
                                           "2.0",
                                           "3.0",
                                           "ASME/ANSI Y14.26M-1987",
                                           "4.0",
                                           "ASME Y14.26M-1989",
                                           "5.0",
                                           "5.1",
                                           "5.2",
                                           "5.3"};
    const int flag = global.IGESVersion();
    out.schema = flag >= 1 && flag <= 11 ? versions[flag] : fmt::format("version flag {}", flag);
    out.originatingSystem = text(global.SystemId());
    // UnitValue() is the file unit in OpenCASCADE's unit (millimetres), despite its comment.
    const double unitMm = global.UnitValue();
    addUnit(out, unitMm);
    transferShapes(reader);
    const TopoDS_Shape shape = reader.OneShape();
    if (shape.IsNull()) {
        throw InputError(
            fmt::format("'{}' holds no shape OpenCASCADE can make ({} entities){}", path.string(),
                        model->NbEntities(), quoted(occtMessages().messages())),
            "export the part as surfaces or a solid from its CAD tool");
    }
    // IGES trimmed surfaces share no edges: sew them into shells so that a closed part gives a
    // closed mesh. A micrometre (or the file's own resolution, if coarser) closes the gaps
    // of a sound export without merging real features of a die.
    BRep_Builder builder;
    TopoDS_Compound all;
    builder.MakeCompound(all);
    for (TopExp_Explorer e(shape, TopAbs_SOLID); e.More(); e.Next()) builder.Add(all, e.Current());
    for (TopExp_Explorer e(shape, TopAbs_SHELL, TopAbs_SOLID); e.More(); e.Next())
        builder.Add(all, e.Current());
    const double tolerance = std::max(1e-3, global.Resolution() * (unitMm > 0 ? unitMm : 1.0));
    BRepBuilderAPI_Sewing sewing(tolerance);
    std::size_t loose = 0;
    for (TopExp_Explorer e(shape, TopAbs_FACE, TopAbs_SHELL); e.More(); e.Next()) {
        sewing.Add(e.Current());
        ++loose;
    }
    if (loose > 0) {
        out.sewingToleranceMm = tolerance;
        sewing.Perform();
        builder.Add(all, sewing.SewedShape());
    }
    for (TopExp_Explorer e(shape, TopAbs_EDGE, TopAbs_FACE); e.More(); e.Next())
        builder.Add(all, e.Current());
    collectBodies(all, {}, {}, out);
    return out;
}

}  // namespace

std::string lengthUnitName(double mm) {
    static const std::pair<double, const char*> units[] = {
        {1.0, "mm"},       {10.0, "cm"},     {1000.0, "m"},   {1e-3, "um"},
        {25.4, "in"},      {304.8, "ft"},    {0.0254, "mil"}, {1e6, "km"},
        {1609344.0, "mi"}, {2.54e-5, "uin"}, {1e-6, "nm"},    {100.0, "dm"}};
    for (const auto& [value, name] : units)
        if (std::abs(mm - value) <= 1e-9 * value) return name;
    return {};
}

CadModel readCadModel(const fs::path& path, CadFormat format) {
    const std::lock_guard<std::mutex> lock(readerMutex());
    occtMessages().clear();
    // Coordinates in millimetres, OpenCASCADE's own unit, whatever the file declares.
    UnitsMethods::SetCasCadeLengthUnit(1.0);
    try {
        if (format == CadFormat::Step) return readStep(path);
        return readIges(path);
    } catch (const Standard_Failure& e) {
        throw InputError(fmt::format("'{}': OpenCASCADE failed while reading it ({}: {})",
                                     path.string(), e.DynamicType()->Name(), e.GetMessageString()),
                         "the file's geometry is broken; export it again, or repair it in its "
                         "CAD tool");
    }
}

}  // namespace sdfdem
