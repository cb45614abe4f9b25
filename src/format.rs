//! How numbers read where people read them, written once.

/// A duration in minutes as "2 h 05 min" (or "45 min"): the time estimate in the written
/// pattern, the report and the front end's panel.
pub fn duration(minutes: f64) -> String {
    let m = minutes.max(0.0).round() as u64;
    if m < 60 {
        format!("{m} min")
    } else {
        format!("{} h {:02} min", m / 60, m % 60)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_hours_and_minutes() {
        assert_eq!(duration(45.2), "45 min");
        assert_eq!(duration(125.0), "2 h 05 min");
        assert_eq!(duration(120.0), "2 h 00 min");
        assert_eq!(duration(-3.0), "0 min");
    }
}
