//! Names that problem files, the command line and JSON use for closed sets of choices
//! (`least-squares`, `roller`, `particle-swarm`, …): one table per enum, written where the
//! enum is declared, so that parsing, printing and the lists in error messages agree.

/// A closed set of choices with one name each.
pub trait Keyword: Copy + PartialEq + Sized + 'static {
    /// Every value with its name, in the order documentation lists them.
    const TABLE: &'static [(Self, &'static str)];

    /// The name used in files and JSON.
    fn name(self) -> &'static str {
        Self::TABLE.iter().find(|(v, _)| *v == self).map_or("", |(_, n)| n)
    }

    /// The value of a name, if it is one.
    fn from_name(name: &str) -> Option<Self> {
        Self::TABLE.iter().find(|(_, n)| *n == name).map(|(v, _)| *v)
    }

    /// Every name, in table order.
    fn names() -> Vec<&'static str> {
        Self::TABLE.iter().map(|(_, n)| *n).collect()
    }
}

/// Declares a fieldless enum together with its [`Keyword`] table, so that the table lists
/// every variant by construction.
macro_rules! keywords {
    ($(#[$meta:meta])* $vis:vis enum $name:ident {
        $($(#[$vmeta:meta])* $variant:ident => $text:literal),+ $(,)?
    }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        $vis enum $name { $($(#[$vmeta])* $variant),+ }

        impl $crate::names::Keyword for $name {
            const TABLE: &'static [(Self, &'static str)] = &[$(($name::$variant, $text)),+];
        }
    };
}
pub(crate) use keywords;

#[cfg(test)]
mod tests {
    use super::*;

    keywords! {
        /// A test enum.
        enum Pick { One => "one", TwoWords => "two-words" }
    }

    #[test]
    fn names_round_trip() {
        for (v, n) in Pick::TABLE {
            assert_eq!(v.name(), *n);
            assert_eq!(Pick::from_name(n), Some(*v));
        }
        assert_eq!(Pick::from_name("three"), None);
        assert_eq!(Pick::names(), vec!["one", "two-words"]);
        assert_eq!(Pick::TwoWords.name(), "two-words");
        assert_eq!(Pick::One.name(), "one");
    }
}
