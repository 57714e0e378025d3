//! A CDR reader for the two messages a recording holds by the million
//! (`geometry_msgs/msg/WrenchStamped`, `sensor_msgs/msg/JointState`) that borrows the
//! message bytes instead of building `String`s and `Vec`s per message: joint names are
//! compared in place and numbers written into the caller's buffer.
//!
//! The rules (OMG CDR as ROS 2 serialises it, the layout of [`crate::ros`]): a 4-byte
//! encapsulation header (`00 00` big endian, `00 01` little endian, 2 option bytes),
//! then the fields in `.msg` order, each primitive aligned to its own size counted from
//! the end of the header; a string is a `u32` length that counts its terminating NUL,
//! then the bytes; a sequence is a `u32` count, then its elements.

/// A cursor over one CDR message body.
pub struct CdrReader<'a> {
    body: &'a [u8],
    at: usize,
    little: bool,
}

/// Why a message is not the declared type.
fn short(what: &str) -> String {
    format!("not a CDR message of the declared type: the message ends inside {what}")
}

impl<'a> CdrReader<'a> {
    /// Reads the encapsulation header of `bytes`.
    pub fn new(bytes: &'a [u8]) -> Result<Self, String> {
        let little = match bytes.get(..4) {
            Some([0, 0, _, _]) => false,
            Some([0, 1, _, _]) => true,
            Some(h) => {
                return Err(format!(
                    "not a CDR message of the declared type: encapsulation {:02x} {:02x} (expected 00 00 or 00 01, plain CDR)",
                    h[0], h[1]
                ));
            }
            None => return Err(short("the encapsulation header")),
        };
        Ok(CdrReader {
            body: &bytes[4..],
            at: 0,
            little,
        })
    }

    fn take<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        let start = self.at.next_multiple_of(N);
        let bytes = self.body.get(start..start + N).ok_or_else(|| short(what))?;
        self.at = start + N;
        Ok(bytes.try_into().expect("N bytes"))
    }

    /// A `uint32`.
    pub fn u32(&mut self, what: &str) -> Result<u32, String> {
        let b = self.take::<4>(what)?;
        Ok(if self.little {
            u32::from_le_bytes(b)
        } else {
            u32::from_be_bytes(b)
        })
    }

    /// An `int32`.
    pub fn i32(&mut self, what: &str) -> Result<i32, String> {
        Ok(self.u32(what)? as i32)
    }

    /// A `float64`.
    pub fn f64(&mut self, what: &str) -> Result<f64, String> {
        let b = self.take::<8>(what)?;
        Ok(if self.little {
            f64::from_le_bytes(b)
        } else {
            f64::from_be_bytes(b)
        })
    }

    /// A `string`, borrowed (its NUL dropped).
    pub fn str(&mut self, what: &str) -> Result<&'a str, String> {
        let n = self.u32(what)? as usize;
        let bytes = self
            .body
            .get(self.at..self.at.saturating_add(n))
            .ok_or_else(|| short(what))?;
        self.at += n;
        let text = match bytes.split_last() {
            Some((0, text)) => text,
            Some(_) => {
                return Err(format!(
                    "not a CDR message of the declared type: {what} lacks its terminating NUL"
                ));
            }
            // A zero length: tolerated as the empty string.
            None => bytes,
        };
        std::str::from_utf8(text)
            .map_err(|e| format!("not a CDR message of the declared type: {what}: {e}"))
    }

    /// A sequence's element count, bounded by the bytes left (each element at least
    /// `min_size` bytes), so that a corrupt count cannot ask for a huge buffer.
    pub fn count(&mut self, what: &str, min_size: usize) -> Result<usize, String> {
        let n = self.u32(what)? as usize;
        if n.saturating_mul(min_size) > self.body.len().saturating_sub(self.at) {
            return Err(short(what));
        }
        Ok(n)
    }

    /// `std_msgs/msg/Header`: the stamp in ns since the Unix epoch (the frame skipped).
    pub fn header(&mut self) -> Result<i64, String> {
        let sec = self.i32("header.stamp.sec")?;
        let nanosec = self.u32("header.stamp.nanosec")?;
        self.str("header.frame_id")?;
        Ok(crate::ros::Time { sec, nanosec }.nanos())
    }
}

/// A `geometry_msgs/msg/WrenchStamped`: its header stamp (ns) and force then torque.
pub fn wrench_stamped(bytes: &[u8]) -> Result<(i64, [f64; 6]), String> {
    let mut r = CdrReader::new(bytes)?;
    let stamp = r.header()?;
    let mut v = [0.0; 6];
    for x in &mut v {
        *x = r.f64("wrench")?;
    }
    Ok((stamp, v))
}

/// A `sensor_msgs/msg/JointState` read in place: its stamp, its name count and the three
/// arrays still in the message bytes.
pub struct JointStateRef<'a> {
    /// Header stamp, ns.
    pub stamp: i64,
    /// How many names it has.
    pub joints: usize,
    /// The `position`, `velocity` and `effort` arrays: (count, reader at the first element).
    arrays: [(usize, CdrReader<'a>); 3],
}

impl<'a> JointStateRef<'a> {
    /// Reads the header, hands each name to `name` (index, name) in message order, and
    /// finds the arrays.
    pub fn read(
        bytes: &'a [u8],
        mut name: impl FnMut(usize, &'a str) -> Result<(), String>,
    ) -> Result<Self, String> {
        let mut r = CdrReader::new(bytes)?;
        let stamp = r.header()?;
        let joints = r.count("name", 4)?;
        for i in 0..joints {
            name(i, r.str("name")?)?;
        }
        let mut array = |what: &str| -> Result<(usize, CdrReader<'a>), String> {
            let n = r.count(what, 8)?;
            // Elements align to 8 (padding after the count only when there is one).
            let start = CdrReader {
                body: r.body,
                at: r.at.next_multiple_of(8),
                little: r.little,
            };
            if n > 0 {
                r.at = start.at + 8 * n;
            }
            if r.at > r.body.len() {
                return Err(short(what));
            }
            Ok((n, start))
        };
        let arrays = [array("position")?, array("velocity")?, array("effort")?];
        Ok(JointStateRef {
            stamp,
            joints,
            arrays,
        })
    }

    /// The lengths of `position`, `velocity` and `effort`.
    pub fn lengths(&self) -> [usize; 3] {
        self.arrays.each_ref().map(|(n, _)| *n)
    }

    /// Element `i` of array `which` (0 position, 1 velocity, 2 effort); `i` below its length.
    pub fn value(&self, which: usize, i: usize) -> f64 {
        let (_, r) = &self.arrays[which];
        let at = r.at + 8 * i;
        let b: [u8; 8] = r.body[at..at + 8].try_into().expect("8 bytes");
        if r.little {
            f64::from_le_bytes(b)
        } else {
            f64::from_be_bytes(b)
        }
    }

    /// Array `which` whole.
    pub fn array(&self, which: usize) -> impl Iterator<Item = f64> + '_ {
        (0..self.arrays[which].0).map(move |i| self.value(which, i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::{self, Header, JointState, Time, Vector3, Wrench, WrenchStamped};

    fn header(sec: i32, nanosec: u32, frame: &str) -> Header {
        Header {
            stamp: Time { sec, nanosec },
            frame_id: frame.into(),
        }
    }

    /// Big endian, by the `cdr` crate (the other implementation these are checked against).
    fn encode_be<T: serde::Serialize>(msg: &T) -> Vec<u8> {
        cdr::serialize::<_, _, cdr::CdrBe>(msg, cdr::Infinite).unwrap()
    }

    #[test]
    fn wrenches_read_as_the_cdr_crate_wrote_them_in_either_byte_order() {
        for frame in ["", "f", "ft", "left_ft", "a_longer_frame_name"] {
            let msg = WrenchStamped {
                header: header(1_767_225_600, 999_999_999, frame),
                wrench: Wrench {
                    force: Vector3 {
                        x: 1.5,
                        y: -2.0,
                        z: 1e-300,
                    },
                    torque: Vector3 {
                        x: f64::MAX,
                        y: -0.0,
                        z: 7.25,
                    },
                },
            };
            let mut le = Vec::new();
            ros::encode(&msg, &mut le);
            for bytes in [le, encode_be(&msg)] {
                let (stamp, v) = wrench_stamped(&bytes).unwrap();
                assert_eq!(stamp, msg.header.stamp.nanos());
                assert_eq!(v, msg.wrench.components(), "{frame:?}");
            }
        }
    }

    #[test]
    fn joint_states_read_as_the_cdr_crate_wrote_them() {
        let names = ["j1", "shoulder_pan", "x", "a_long_joint_name"];
        for (n, frame, velocity, effort) in [
            (4, "", true, true),
            (3, "base", false, false),
            (1, "b", true, false),
            (0, "", false, false),
        ] {
            let msg = JointState {
                header: header(-3, 17, frame),
                name: names[..n].iter().map(|s| s.to_string()).collect(),
                position: (0..n).map(|i| i as f64 * 0.5 - 1.0).collect(),
                velocity: if velocity {
                    (0..n).map(|i| i as f64 + 0.125).collect()
                } else {
                    vec![]
                },
                effort: if effort {
                    (0..n).map(|i| -(i as f64)).collect()
                } else {
                    vec![]
                },
            };
            let mut le = Vec::new();
            ros::encode(&msg, &mut le);
            for bytes in [le, encode_be(&msg)] {
                let mut read_names = Vec::new();
                let js = JointStateRef::read(&bytes, |i, name| {
                    assert_eq!(i, read_names.len());
                    read_names.push(name.to_string());
                    Ok(())
                })
                .unwrap();
                assert_eq!(js.stamp, msg.header.stamp.nanos());
                assert_eq!((js.joints, &read_names), (n, &msg.name));
                assert_eq!(js.array(0).collect::<Vec<_>>(), msg.position);
                assert_eq!(js.array(1).collect::<Vec<_>>(), msg.velocity);
                assert_eq!(js.array(2).collect::<Vec<_>>(), msg.effort);
            }
        }
    }

    #[test]
    fn a_message_cut_anywhere_is_an_error_not_a_panic() {
        let msg = JointState {
            header: header(1, 2, "frame"),
            name: vec!["a".into(), "b".into()],
            position: vec![1.0, 2.0],
            velocity: vec![3.0, 4.0],
            effort: vec![5.0, 6.0],
        };
        let mut bytes = Vec::new();
        ros::encode(&msg, &mut bytes);
        let names = |_: usize, _: &str| Ok(());
        for cut in 0..bytes.len() {
            assert!(JointStateRef::read(&bytes[..cut], names).is_err(), "{cut}");
        }
        let wrench = WrenchStamped {
            header: header(1, 2, "ft"),
            wrench: Wrench::default(),
        };
        let mut wrench_bytes = Vec::new();
        ros::encode(&wrench, &mut wrench_bytes);
        for cut in 0..wrench_bytes.len() {
            assert!(wrench_stamped(&wrench_bytes[..cut]).is_err(), "{cut}");
        }
        // A count far beyond the message is refused before anything is read.
        let mut huge = bytes.clone();
        let names_at = 4 + 8 + 4 + "frame\0".len() + 2; // aligned to 4
        huge[names_at..names_at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(JointStateRef::read(&huge, names).is_err());
    }
}
