//! The autopilot's active modes as one 32-bit word, for the link's status frames.
//!
//! | bits | field |
//! |---|---|
//! | 0–3 | lateral mode ([`Lateral`]) |
//! | 4–7 | vertical mode ([`Vertical`]) |
//! | 8–15 | mode transitions so far (mod 256) |
//! | 16 | decision height reached |
//! | 17 | a navigation signal was lost while coupled (the mode reverted to a basic hold) |

/// Lateral modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Lateral {
    /// Roll-attitude hold.
    RollHold = 0,
    /// Heading hold.
    HeadingHold = 1,
    /// Heading select.
    HeadingSelect = 2,
    /// Localizer armed: flying the basic mode until capture.
    LocArmed = 3,
    /// Localizer captured: turning onto the course.
    LocCapture = 4,
    /// Localizer tracking.
    LocTrack = 5,
    /// VOR-NAV armed.
    VorArmed = 6,
    /// VOR radial captured.
    VorCapture = 7,
    /// VOR radial tracking.
    VorTrack = 8,
    /// Over the station (cone of confusion, TO/FROM change): course held.
    VorPassage = 9,
}

/// Vertical modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Vertical {
    /// Pitch-attitude hold.
    PitchHold = 0,
    /// Altitude hold.
    AltitudeHold = 1,
    /// Altitude select.
    AltitudeSelect = 2,
    /// Glideslope armed.
    GsArmed = 3,
    /// Glideslope captured.
    GsCapture = 4,
    /// Glideslope tracking.
    GsTrack = 5,
}

impl Lateral {
    /// The mode's name.
    pub const fn name(self) -> &'static str {
        match self {
            Self::RollHold => "roll hold",
            Self::HeadingHold => "heading hold",
            Self::HeadingSelect => "heading select",
            Self::LocArmed => "LOC armed",
            Self::LocCapture => "LOC capture",
            Self::LocTrack => "LOC track",
            Self::VorArmed => "VOR armed",
            Self::VorCapture => "VOR capture",
            Self::VorTrack => "VOR track",
            Self::VorPassage => "VOR station passage",
        }
    }
    /// The mode with this code.
    pub fn from_code(c: u8) -> Option<Self> {
        const ALL: [Lateral; 10] = [
            Lateral::RollHold,
            Lateral::HeadingHold,
            Lateral::HeadingSelect,
            Lateral::LocArmed,
            Lateral::LocCapture,
            Lateral::LocTrack,
            Lateral::VorArmed,
            Lateral::VorCapture,
            Lateral::VorTrack,
            Lateral::VorPassage,
        ];
        ALL.get(c as usize).copied()
    }
}

impl Vertical {
    /// The mode's name.
    pub const fn name(self) -> &'static str {
        match self {
            Self::PitchHold => "pitch hold",
            Self::AltitudeHold => "altitude hold",
            Self::AltitudeSelect => "altitude select",
            Self::GsArmed => "G/S armed",
            Self::GsCapture => "G/S capture",
            Self::GsTrack => "G/S track",
        }
    }
    /// The mode with this code.
    pub fn from_code(c: u8) -> Option<Self> {
        const ALL: [Vertical; 6] = [
            Vertical::PitchHold,
            Vertical::AltitudeHold,
            Vertical::AltitudeSelect,
            Vertical::GsArmed,
            Vertical::GsCapture,
            Vertical::GsTrack,
        ];
        ALL.get(c as usize).copied()
    }
}

/// The packed mode word.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModeWord {
    /// Lateral mode.
    pub lateral: Lateral,
    /// Vertical mode.
    pub vertical: Vertical,
    /// Transitions so far (mod 256).
    pub transitions: u8,
    /// Decision height reached.
    pub decision_height: bool,
    /// A signal was lost while coupled.
    pub signal_lost: bool,
}

impl ModeWord {
    /// Packs the word.
    pub fn pack(&self) -> u32 {
        (self.lateral as u32)
            | (self.vertical as u32) << 4
            | (self.transitions as u32) << 8
            | (self.decision_height as u32) << 16
            | (self.signal_lost as u32) << 17
    }
    /// Unpacks a word; `None` for an unknown mode code.
    pub fn unpack(w: u32) -> Option<Self> {
        Some(Self {
            lateral: Lateral::from_code((w & 0xF) as u8)?,
            vertical: Vertical::from_code((w >> 4 & 0xF) as u8)?,
            transitions: (w >> 8 & 0xFF) as u8,
            decision_height: w >> 16 & 1 == 1,
            signal_lost: w >> 17 & 1 == 1,
        })
    }
}
