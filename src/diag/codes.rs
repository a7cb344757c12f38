//! The registry of diagnostic codes: the one place where codes are defined.
//!
//! A code never changes meaning once released. `asmc explain CODE` prints the
//! explanation, and `docs/diagnostics.md` is checked against this table by a test.

use super::Severity;

macro_rules! codes {
    ($($variant:ident = $code:literal, $severity:ident, $title:literal, $explanation:literal;)*) => {
        /// A stable diagnostic code.
        #[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Code { $(#[doc = concat!("`", $code, "`: ", $title, ".")] $variant,)* }

        impl Code {
            /// Every code, in registry order.
            pub const ALL: &'static [Code] = &[$(Code::$variant,)*];

            /// The code as users see it, e.g. `E0301`.
            pub fn as_str(self) -> &'static str {
                match self { $(Code::$variant => $code,)* }
            }

            /// The severity a diagnostic with this code has.
            pub fn severity(self) -> Severity {
                match self { $(Code::$variant => Severity::$severity,)* }
            }

            /// A short title for the code's documentation.
            pub fn title(self) -> &'static str {
                match self { $(Code::$variant => $title,)* }
            }

            /// What the diagnostic means and how to fix it.
            pub fn explanation(self) -> &'static str {
                match self { $(Code::$variant => $explanation,)* }
            }

            /// The code a user typed (`asmc explain e0301`), in either case; `None` for an
            /// unknown code.
            pub fn parse(text: &str) -> Option<Code> {
                Code::ALL.iter().copied().find(|c| c.as_str().eq_ignore_ascii_case(text))
            }
        }
    };
}

codes! {
    Syntax = "E0101", Error, "syntax error",
        "The text does not follow the grammar of the language. The label points at the first \
         token that could not be read and says what was expected there. The compiler goes on at \
         the next statement of the block (the next line, or after the next `;`), and the item's \
         other statements are still checked; where a bracket is never closed it goes on at the \
         next top-level item (a line that starts with `part`, `tool`, `assembly`, ...). So one \
         typo does not hide the errors after it. What the item lacks because of the error (a \
         property on the line that could not be read) is not reported until it is fixed.";
    NotSource = "E0102", Error, "not an asmc or LDraw file",
        "A file given to asmc, or named by `use`, is not of the kind it should be: `use \"...\"` \
         imports `.asm` files, `use ldraw \"...\"` LDraw models (`.ldr`, `.mpd`, `.dat`), and a \
         file that has the right name but none of the right content (binary data, another \
         format) is reported once, with what it seems to be. asmc never shows the contents \
         of such a file: it may be a file that should not be printed (a key, the environment \
         of a process), named by a model downloaded from elsewhere.";

    UnknownProperty = "E0201", Error, "unknown property",
        "A block contains a statement whose keyword is not a property of that kind of block, \
         e.g. `shpe` in a `part`. The help line suggests the nearest known property and lists \
         the ones that exist.";
    MissingProperty = "E0202", Error, "missing property",
        "A block lacks a property it needs, e.g. a `part` with no `shape` or a `grasp` with no \
         `tool`. Add the property named in the message.";
    DuplicateProperty = "E0203", Error, "property given twice",
        "A property that can appear only once in its block appears twice. The second occurrence \
         is labelled, the first is shown too. Remove one of them.";
    BadArguments = "E0204", Error, "bad arguments",
        "A call such as `box(...)`, `cylinder(...)` or `pinch(...)` has an unknown named \
         argument, a missing argument, or too many arguments.";
    UnknownKind = "E0205", Error, "unknown kind",
        "The kind after `:` in a declaration (`tool t: parallel_gripper`, `grasp g: pinch(x)`) \
         or a shape constructor (`box`, `cylinder`, `mesh`) is not one the language knows.";
    MisplacedStatement = "E0206", Error, "statement not allowed here",
        "A statement appears in a block where it has no meaning, e.g. an `a before b` \
         constraint inside a `part`, a part instance inside a `tool`, or a declaration that \
         needs a name but has none.";

    UnknownName = "E0301", Error, "unknown name",
        "A name does not refer to anything in scope: not an item of this file, not imported, \
         and not a constant. The help line suggests the closest name in scope, if there is one.";
    DuplicateDefinition = "E0302", Error, "duplicate definition",
        "Two items in the same file, or two imports, bind the same name. Both places are \
         labelled. Rename one, or import it under another name with `use ... as ...`.";
    UnknownModule = "E0303", Error, "module not found",
        "A `use` names a standard-library module that does not exist (`use std::legoo`) or a \
         file that cannot be read (`use \"parts/pegs.asm\"`). File paths are relative to the \
         file that contains the `use`.";
    ImportCycle = "E0304", Error, "import cycle",
        "Files import each other in a cycle. The chain of imports is listed. Move the shared \
         items into a third file that both import.";
    WrongKind = "E0305", Error, "wrong kind of item",
        "A name refers to an item of another kind than the place requires, e.g. a grasp \
         whose `tool` names a part, or a part instance whose type is a tool.";
    UnknownImport = "E0306", Error, "unknown item in import",
        "A `use module::{a, b}` names an item the module does not define.";

    AmbiguousName = "E0307", Error, "ambiguous name",
        "A name is defined by more than one module imported with `*`, and neither this module \
         nor a named import defines it. Import the one you mean by name (`use a::name`): a \
         named import wins over `*`.";

    UnitMismatch = "E0401", Error, "unit mismatch",
        "A quantity has the wrong dimension for its place: a length where an angle belongs, a \
         time where a length belongs, or an arithmetic expression that adds a length to an \
         angle. Lengths take mm, cm, m, in, stud, plate, brick or ldu; angles deg or rad; \
         times s or ms.";
    MissingUnit = "E0402", Error, "missing unit",
        "A bare number stands where a quantity with a unit is required. Write the unit, e.g. \
         `4 mm`. A plain `0` is accepted anywhere, and inside an assembly with a `grid`, bare \
         numbers in positions count grid cells.";
    NonPositive = "E0403", Error, "size must be positive",
        "A size, radius, height, distance or count is zero or negative. Geometry needs \
         strictly positive dimensions.";
    NotFinite = "E0404", Error, "value is not finite",
        "An expression evaluates to infinity or NaN, usually through a division by zero.";
    OutOfRange = "E0405", Error, "value out of range",
        "A value lies outside the range its property allows: an opening whose minimum exceeds \
         its maximum, a contact fraction above 100 %, a negative cost, a home configuration \
         with the wrong number of joints or outside the joint limits, a length beyond 1000 m, a \
         plan setting past its limit (time budget, motion timeout or resolution), or a word that is not one \
         of the allowed values (a pinch axis other than `x` or `y`, an unknown objective, or `travel` ranked above \
         a grasp criterion of the objective).";
    TypeMismatch = "E0406", Error, "wrong type of value",
        "A value has the wrong shape: a tuple of two where a position of three is needed, a \
         string where a number is needed, a list where one value is needed.";
    ConstCycle = "E0407", Error, "constant defined in terms of itself",
        "A `const` refers to itself, directly or through other constants, so it has no value.";
    UnknownUnit = "E0408", Error, "unknown unit",
        "A number is followed by a word that is not a unit, e.g. `90 dgr` or `5 mmm`. The \
         help names the unit it most likely means (an editor offers it as a quick fix), or \
         lists the units: mm, cm, m, in, stud, plate, brick and ldu for lengths, deg and rad \
         for angles, s and ms for times, and % for ratios.";

    StepUnknownPart = "E0501", Error, "step names an unknown part",
        "A step lists a part instance that the assembly does not declare.";
    PartInTwoSteps = "E0502", Error, "part in more than one step",
        "A part instance is placed in two steps (or twice in one step). Each part is placed \
         exactly once; both places are labelled.";
    PartInNoStep = "E0503", Error, "part in no step",
        "A part instance is declared but no step places it, so the plan would never build it. \
         Add it to a step, or declare it inside one.";
    BeforeCycle = "E0504", Error, "cyclic ordering constraints",
        "The `a before b` constraints form a cycle, so no order satisfies them all. Every \
         constraint on the cycle is labelled; drop one.";
    BeforeAgainstSteps = "E0505", Error, "constraint contradicts the steps",
        "An `a before b` constraint asks for `a` first, but `b` is in an earlier step than `a`. \
         Steps are built in order, so this cannot hold. Move one of the parts to another step, \
         or drop the constraint.";
    RecursiveAssembly = "E0506", Error, "assembly contains itself",
        "A subassembly is placed inside itself, directly or through other subassemblies.";
    TooManyParts = "E0514", Error, "assembly too large",
        "An assembly expands to more than 200,000 parts: each placement of a subassembly \
         builds all of its parts again, so a few levels of submodels that each place the next \
         several times multiply quickly. Beyond this, the plan and its geometry would not fit \
         in a machine's memory. Place large subassemblies fewer times.";
    DuplicateInstance = "E0507", Error, "duplicate instance name",
        "Two part instances or subassembly placements in one assembly have the same name.";
    NoGraspFits = "E0508", Error, "no grasp can hold the part",
        "None of the cell's grasps can hold this part type: every pinch is narrower than the \
         part (or grips it above its top) and there is no top grasp that applies. The help line \
         gives each grasp's reason. Add a wider gripper or a top grasp.";
    GraspTooNarrow = "W0509", Warning, "only fallback grasps fit a part",
        "No preferred (non-fallback) grasp of the cell can hold this part type, so every such \
         part will be placed with a fallback grasp. A pinch cannot hold a part that, with the \
         clearance on both sides, is wider than the gripper's maximum opening, nor a part lower \
         than the grasp's contact height. A pinch that cannot hold a part while another \
         preferred grasp can is not reported: the sequencer simply does not use it. The \
         warning labels the parts of that type (the first five); W0703 does not repeat it \
         per grasp.";
    NoRootAssembly = "E0510", Error, "nothing to compile",
        "`asmc compile` needs exactly one assembly placed in a cell (`assembly name in cell`). \
         The file has none, or several and no `--assembly` option chose one.";
    FileNotFound = "E0511", Error, "referenced file not found",
        "A file named by a property (a robot's or tool's `urdf`, a part's `mesh`) cannot be read. Paths \
         are relative to the file that names them; standard-library paths to the stdlib.";
    BadUrdf = "E0512", Error, "robot description cannot be used",
        "The URDF file of a robot or a tool is malformed, lacks the link or joints the \
         declaration names (a robot's `flange` link, the joints of `home`, a gripper's \
         `jaw`), names a mesh that cannot be found or read, or has a number that cannot be \
         used: a collision size that is not above zero, a joint limit that is not finite or \
         a `lower` above `upper`, a negative velocity or effort limit. A robot's own hand (`hand`, \
         and a tool with `root` at it) must hang from the flange by fixed joints and be mounted \
         where the URDF puts it.";
    ToolIntoArm = "E0516", Error, "the tool points into the arm",
        "A tool of the cell, mounted on the robot's flange as its `mount` says (by default \
         along the flange link's +z), points back into the arm and lies inside one of its \
         links: the flange link's frame is turned the wrong way (its +z should point out of \
         the flange face, as ROS-Industrial's `tool0` does), or the `mount` turns the tool \
         round. Every pose would put the tool through the wrist, so no part could be reached. \
         Name a flange link whose +z points out of the arm, or turn the tool in its `mount`: \
         the help gives the rotation that points it out.";
    BadMotionProblem = "E0515", Error, "motion problem cannot be read",
        "A MoveIt planning scene (a cell's `scene`, or given to `asmc bench-motion`) or a \
         motion-plan request cannot be used: it is not YAML, a collision object has a primitive other than a box, cylinder \
         or sphere or the wrong number of dimensions, an orientation is not a unit quaternion, \
         the goal is not a joint goal or names a joint the robot does not move, or a scene has \
         no request beside it (`sceneNNNN.yaml` pairs with `requestNNNN.yaml`).";
    ToolKindMismatch = "E0513", Error, "grasp does not fit its tool",
        "A grasp's kind needs another kind of tool: a `pinch` needs a `parallel_gripper`, a \
         `top` grasp a `press` tool or a gripper.";

    PartsOverlap = "E0701", Error, "parts overlap",
        "Two part instances (or a part and a fixture of the cell) share space. Parts may touch \
         (LEGO bodies are 0.2 mm undersize, so neighbours on the stud grid are 0.2 mm apart), \
         but not intersect by more than 0.05 mm. Both parts are labelled.";
    PartFloats = "E0702", Error, "part rests on nothing",
        "A part's underside is neither on the build surface (z = 0 of its assembly) nor on the \
         top of another part, no stud, pin or axle joins it to one, and it touches nothing that \
         could hold it by contact, so it would fall when released. Parts that hold only one \
         another (a plate on the studs of a brick that rests on nothing) fall together: one \
         diagnostic names them all. Put it on the surface or on a part, or join it to one.";

    PartsSettled = "W0704", Warning, "floating parts set down on the build surface",
        "Parts that would be E0702, held by nothing and touching nothing else (an object of a \
         display scene that stands apart, a figure drawn in mid-air), in an assembly that says \
         `floating settle`, as an imported LDraw model's main model does: they are built \
         straight below where the file puts them, standing on the build surface, since \
         nothing is in the way down. The plan places them there. To build them where the \
         file has them, join them to the model.";
    GraspDropped = "W0703", Warning, "grasp never usable on some parts",
        "A grasp of the cell can never hold these parts, whatever the order: the part is wider \
         than the gripper opens, the contact height lies above it, or the tool at that grasp \
         hits a fixture of the cell or the build surface, or the arm cannot reach it there \
         (measured from the arm's shoulder, as E0803 is). A pinch too narrow for a part type \
         that only fallback grasps fit is W0509's, once per type, not this warning's. The \
         sequencer uses the part's other grasps; if none is left, sequencing reports E0801.";

    NoValidOrder = "E0801", Error, "no valid build order",
        "No order of a step's parts, with any choice of grasps, places every part supported, \
         without lowering it through a part already placed and without the tool hitting one. \
         The parts labelled form the smallest such set found (proved minimal when the message \
         says so); each label says what stands in its way. Relax a `before` constraint or a step \
         boundary, or add a grasp that fits (a `top` tool reaches parts no pinch can).";
    PlanInvalid = "E0802", Error, "plan fails verification",
        "A plan (from `asmc verify`, or one the sequencer produced) breaks a rule: a part placed \
         twice or never, out of step order, unsupported when placed, lowered through a placed \
         part, or held by a tool that hits a placed part. asmc never writes such a plan.";

    PartsGrouped = "W0806", Warning, "hanging parts joined first, as a subassembly",
        "No order builds a step part by part: some of its parts hang (nothing below holds \
         them; their studs go up into the parts above, or they clip on from the side), in an \
         assembly that says `hanging group`, as every assembly of an imported LDraw model \
         does. asmc joins each such part to the parts of its step it hangs from, first, on \
         the fixture (turned over where the hanging parts need it), and places that \
         subassembly as one unit, as a person holding them in the hand would. Where that \
         does not help, it tries the same with the joined parts of the step's smallest \
         conflicting set (a tile the tool cannot reach inside the shell it rests in). It \
         keeps a group only where fewer steps fail. The plan's `formed` lists each subassembly and its \
         parts, and `asmc verify` forms the same ones. To build the step part by part, give \
         the hanging parts something to rest on, or write `hanging error`.";
    SequencerGaveUp = "E0805", Error, "no build order found within the budget",
        "The sequencer's search ran out of its budget before it found an order for a step or \
         proved that none exists. The parts labelled are those its deepest attempt could not \
         place. This is not a proof that the step is impossible: raise the budget \
         (`sequencer exact(nodes: N)` in the `plan` block), or split the step.";

    LdrawSyntax = "E0901", Error, "malformed LDraw line",
        "A line of an LDraw file cannot be read: a type-1 line needs a colour, 12 numbers and a \
         file name; lines of types 2 to 5 need a colour and 2, 3 or 4 points; other line types \
         do not exist. The line is skipped, so the model may miss a part.";
    LdrawUnknownPart = "E0902", Error, "LDraw part not found",
        "A type-1 line references a file that is neither a submodel of the document, nor a part \
         of the standard library, nor in the LDraw parts library. Give the library with \
         `--ldraw-library DIR` or the `LDRAWDIR` environment variable (the folder that holds \
         `parts/` and `p/`).";
    LdrawRecursive = "E0903", Error, "LDraw submodel contains itself",
        "A submodel references itself, directly or through other submodels, so it would be \
         infinitely large. The reference that closes the loop is skipped.";
    LdrawBadMatrix = "E0904", Error, "LDraw placement cannot be used",
        "A type-1 line's matrix is singular (it flattens the part or submodel), or scales or \
         skews a submodel, which cannot be built as one rigid unit. A submodel's matrix must be \
         a rotation or the mirror image of one (a mirrored submodel is built as its own, \
         mirrored assembly), each axis of length 1 and the axes at right angles within 3 %, \
         so that matrices rounded to a few decimals pass. Parts may also be scaled; their \
         collision box follows the matrix.";
    LdrawEmpty = "E0905", Error, "LDraw model places no parts",
        "The LDraw file's main model contains no part, directly or through its submodels, so \
         there is nothing to build.";
    LdrawNotAPart = "W0906", Warning, "LDraw line places no real part",
        "A type-1 line places a file of the parts library that is no part a robot could pick \
         up: a helper (`light.dat`, a light source for renderers; `!CATEGORY Helper`) or a \
         primitive (`stud.dat` and the like, pieces of parts' geometry, which some models place \
         on their own for the look). It is left out of the build; the rest of the model is \
         planned without it.";
    LdrawDuplicate = "W0907", Warning, "LDraw part placed twice in the same place",
        "A type-1 line places the same file, with the same matrix at the same position (to \
         0.01 LDU), as an earlier line of its model file: two copies of one part in one space, \
         which no robot can build and renderers draw as one. Editors make such lines when a \
         part is pasted twice. The later line is left out of the build.";

    Unreachable = "E0803", Error, "the arm cannot reach a part",
        "No collision-free configuration of the cell's robot puts the tool where the action \
         needs it: above the part at the feeder, above its place, or on the straight way down \
         into it. The message says how far the flange would be from the arm's shoulder (the \
         origin of its first joint that is not a base yaw, the KR5's axis 2) against the \
         farthest the flange gets from it over the joints' ranges, and so how far beyond the \
         reach that is, or that it is within reach and the tool's angle there is the \
         trouble. Move the assembly or the robot. It is also given at a subassembly that its build leaves one \
         way up on its fixture and that goes in another way up: the arm holds it from above and \
         cannot turn it over, and asmc does not yet turn a finished subassembly over at the \
         station. Build the submodel the way it goes in, or compile with `--no-motion`.";
    MotionTimeLimit = "E0806", Error, "motion planning out of time",
        "The motion stage took longer than the plan's `total` time (`motion rrt_connect(total: T)`, \
         10 minutes by default) and stopped. The message says how far it got; the label points \
         at the part it stopped before. No plan is written. Raise `total`, or build fewer parts.";
    NoMotion = "E0804", Error, "no motion found",
        "RRT-Connect found no collision-free motion for an action within the plan's motion \
         `iterations` (per free-space move) or `timeout` (per action, on the clock); the message \
         says which. The arm may be boxed in by placed parts or fixtures, or the bound too low.";

    Io = "E0601", Error, "cannot read input",
        "An input file given on the command line cannot be read.";
}
