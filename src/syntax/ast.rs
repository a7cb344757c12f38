//! The syntax tree: every node carries the byte span it came from.
//!
//! The tree follows the grammar closely and keeps what the formatter needs (the text of
//! number literals, the order of statements). Meaning (which properties a `part` has,
//! what a name refers to) is decided later, in `check`.

use crate::source::{FileId, Span};
use crate::units::Unit;

#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

/// `a`, `std::lego`, `lego::brick_2x4`.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    pub segments: Vec<Ident>,
    pub span: Span,
}

impl Path {
    pub fn last(&self) -> &Ident {
        &self.segments[self.segments.len() - 1]
    }

    pub fn is_single(&self) -> bool {
        self.segments.len() == 1
    }

    pub fn to_text(&self) -> String {
        self.segments.iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join("::")
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Module {
    pub file: FileId,
    pub items: Vec<Item>,
    /// Names of items that had syntax errors: they exist, so uses of them are not
    /// reported again as unknown.
    pub unparsed_names: Vec<Ident>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    Use(Use),
    Const(Const),
    Decl(Decl),
}

impl Item {
    pub fn span(&self) -> Span {
        match self {
            Item::Use(u) => u.span,
            Item::Const(c) => c.span,
            Item::Decl(d) => d.span,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Use {
    pub module: ModuleRef,
    /// `use ldraw "file"`: the name binds the model's main assembly.
    pub ldraw: bool,
    pub tail: UseTail,
    pub span: Span,
}

impl Use {
    /// The module (or item) path as written: `std::lego::brick_2x4`, `"pegs.asm"`.
    pub fn module_text(&self) -> String {
        match &self.module {
            ModuleRef::Std(p) => p.to_text(),
            ModuleRef::File { path, .. } => format!("\"{path}\""),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum ModuleRef {
    /// `std::lego`
    Std(Path),
    /// `"parts/pegs.asm"`, relative to the importing file.
    File { path: String, span: Span },
}

impl ModuleRef {
    pub fn span(&self) -> Span {
        match self {
            ModuleRef::Std(p) => p.span,
            ModuleRef::File { span, .. } => *span,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum UseTail {
    /// `use std::lego`: binds the module under its last segment (or file stem).
    Module,
    /// `use "pegs.asm" as fixture`
    Alias(Ident),
    /// `use std::lego::{brick_2x4, plate_6x6}`
    List(Vec<Ident>),
    /// `use std::lego::*`
    Glob(Span),
    /// `use std::robots::kr5_sixx`, `use "cell.asm"::bench as b`: one item.
    Single { item: Ident, alias: Option<Ident> },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Const {
    pub name: Ident,
    pub value: Expr,
    pub span: Span,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum DeclKind {
    Part,
    Tool,
    Grasp,
    Robot,
    Cell,
    Assembly,
    Plan,
}

impl DeclKind {
    pub fn keyword(self) -> &'static str {
        match self {
            DeclKind::Part => "part",
            DeclKind::Tool => "tool",
            DeclKind::Grasp => "grasp",
            DeclKind::Robot => "robot",
            DeclKind::Cell => "cell",
            DeclKind::Assembly => "assembly",
            DeclKind::Plan => "plan",
        }
    }

    pub fn from_keyword(text: &str) -> Option<DeclKind> {
        Some(match text {
            "part" => DeclKind::Part,
            "tool" => DeclKind::Tool,
            "grasp" => DeclKind::Grasp,
            "robot" => DeclKind::Robot,
            "cell" => DeclKind::Cell,
            "assembly" => DeclKind::Assembly,
            "plan" => DeclKind::Plan,
            _ => return None,
        })
    }
}

/// `part brick(nx: count, ny: count) { ... }`, `tool pg70: parallel_gripper { ... }`,
/// `assembly tower in bench at (400 mm, 0, 0) { ... }`, `plan { ... }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Decl {
    pub kind: DeclKind,
    pub kind_span: Span,
    pub name: Option<Ident>,
    pub params: Option<Vec<Param>>,
    pub base: Option<Base>,
    pub placement: Option<InClause>,
    pub body: Option<Block>,
    /// Set when statements of the body had syntax errors: they are left out, so what the
    /// item lacks is not to be reported, nor is the item to be used.
    pub incomplete: Option<Incomplete>,
    pub span: Span,
}

/// What is known of the statements of a declaration that could not be read.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Incomplete {
    /// Every word they contain: any name one of them may have declared.
    pub words: Vec<String>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: Ident,
    pub ty: Ident,
    pub default: Option<Expr>,
    pub span: Span,
}

/// `: parallel_gripper` or `: brick(2, 4)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Base {
    pub path: Path,
    pub args: Option<Vec<Arg>>,
    pub span: Span,
}

/// `in bench at (400 mm, 0, 0)`
#[derive(Clone, Debug, PartialEq)]
pub struct InClause {
    pub cell: Path,
    pub pose: Pose,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    pub stmts: Vec<Stmt>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    /// `a before b`
    Before { first: Ident, then: Ident, span: Span },
    /// `a: brick_2x4 at (0, 0) level 1`
    Instance { name: Ident, ty: Path, args: Option<Vec<Arg>>, pose: Pose, span: Span },
    /// `box(1 mm, 2 mm, 3 mm) at (0, 0, 1 mm)`
    Call { call: Call, pose: Pose, span: Span },
    /// `shape box(...) at (...)`, `step "base" { ... }`, `feeder at (...)`, `top`
    Prop { key: Ident, values: Vec<Expr>, pose: Pose, block: Option<Block>, span: Span },
}

impl Stmt {
    pub fn span(&self) -> Span {
        match self {
            Stmt::Before { span, .. }
            | Stmt::Instance { span, .. }
            | Stmt::Call { span, .. }
            | Stmt::Prop { span, .. } => *span,
        }
    }
}

#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum PoseClauseKind {
    At,
    Level,
    Rot,
}

impl PoseClauseKind {
    pub fn keyword(self) -> &'static str {
        match self {
            PoseClauseKind::At => "at",
            PoseClauseKind::Level => "level",
            PoseClauseKind::Rot => "rot",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct PoseClause {
    pub kind: PoseClauseKind,
    pub value: Expr,
    pub span: Span,
}

/// `at (x, y, z) level n rot angle`, every clause optional.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Pose {
    pub clauses: Vec<PoseClause>,
}

impl Pose {
    pub fn is_empty(&self) -> bool {
        self.clauses.is_empty()
    }

    pub fn get(&self, kind: PoseClauseKind) -> Option<&PoseClause> {
        self.clauses.iter().find(|c| c.kind == kind)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

impl BinOp {
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
        }
    }
}

#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum UnOp {
    Neg,
    Pos,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// `4`, `4.8 mm`, `90 deg`; `text` is the literal as written.
    Number {
        value: f64,
        text: String,
        unit: Option<(UnitName, Span)>,
    },
    Str(String),
    Bool(bool),
    Path(Path),
    Call(Call),
    List(Vec<Expr>),
    Tuple(Vec<Expr>),
    Paren(Box<Expr>),
    Range(Box<Expr>, Box<Expr>),
    Unary(UnOp, Box<Expr>),
    Binary(BinOp, Box<Expr>, Box<Expr>),
}

/// The unit after a number, as written.
#[derive(Clone, Debug, PartialEq)]
pub enum UnitName {
    Known(Unit),
    /// A word in the place of a unit that is not one (`90 dgr`), which `check` reports.
    Unknown(String),
}

impl UnitName {
    pub fn text(&self) -> &str {
        match self {
            UnitName::Known(unit) => unit.symbol(),
            UnitName::Unknown(word) => word,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    pub callee: Path,
    pub args: Vec<Arg>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Arg {
    pub name: Option<Ident>,
    pub value: Expr,
    pub span: Span,
}
