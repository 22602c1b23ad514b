/* CAN controller driver (bsp/can.h). */
#include "bsp/bsp.h"
#include "bsp/can.h"

#define CAN(off) REG32(CAN0_BASE + (off))

int can_init(int loopback)
{
    if (CAN(CAN_ID) != CAN_ID_VALUE) return -1;
    CAN(CAN_CTRL) = 0;
    CAN(CAN_INT_ENABLE) = 0;
    for (unsigned n = 0; n < CAN_FILTERS; ++n) CAN(CAN_FILTER(n) + CAN_FILTER_CTRL) = 0;
    while (CAN(CAN_STATUS) & CAN_STATUS_RX_PENDING) CAN(CAN_RX_POP) = 1;
    CAN(CAN_INT_CLEAR) = CAN_INT_TX_DONE(0) | CAN_INT_TX_DONE(1) | CAN_INT_TX_DONE(2) | CAN_INT_RX_OVERFLOW | CAN_INT_ERROR;
    CAN(CAN_CTRL) = CAN_CTRL_ENABLE | (loopback ? CAN_CTRL_LOOPBACK : 0u);
    return 0;
}

static uint32_t id_word(const struct can_msg* m)
{
    return (m->extended ? CAN_ID_IDE : 0u) | (m->remote ? CAN_ID_RTR : 0u) | (m->id & (m->extended ? 0x1FFFFFFFu : 0x7FFu));
}

int can_send(const struct can_msg* m)
{
    for (unsigned mb = 0; mb < CAN_MAILBOXES; ++mb) {
        const uint32_t b = CAN_MB(mb);
        if (CAN(b + CAN_MB_STATUS) & CAN_MB_PENDING) continue;
        CAN(b + CAN_MB_ID) = id_word(m);
        CAN(b + CAN_MB_DLC) = m->dlc;
        CAN(b + CAN_MB_DATA_LO) = (uint32_t)m->data[0] | ((uint32_t)m->data[1] << 8) | ((uint32_t)m->data[2] << 16) |
                                  ((uint32_t)m->data[3] << 24);
        CAN(b + CAN_MB_DATA_HI) = (uint32_t)m->data[4] | ((uint32_t)m->data[5] << 8) | ((uint32_t)m->data[6] << 16) |
                                  ((uint32_t)m->data[7] << 24);
        CAN(b + CAN_MB_CMD) = CAN_CMD_REQUEST;
        return (int)mb;
    }
    return -1;
}

void can_abort(unsigned mb) { CAN(CAN_MB(mb) + CAN_MB_CMD) = CAN_CMD_ABORT; }
uint32_t can_mailbox_status(unsigned mb) { return CAN(CAN_MB(mb) + CAN_MB_STATUS); }

int can_receive(struct can_msg* m)
{
    if (!(CAN(CAN_STATUS) & CAN_STATUS_RX_PENDING)) return 0;
    const uint32_t id = CAN(CAN_RX_ID);
    m->extended = (id & CAN_ID_IDE) ? 1 : 0;
    m->remote = (id & CAN_ID_RTR) ? 1 : 0;
    m->id = id & 0x1FFFFFFFu;
    m->dlc = (uint8_t)CAN(CAN_RX_DLC);
    const uint32_t lo = CAN(CAN_RX_DATA_LO), hi = CAN(CAN_RX_DATA_HI);
    for (unsigned i = 0; i < 4; ++i) {
        m->data[i] = (uint8_t)(lo >> (8 * i));
        m->data[4 + i] = (uint8_t)(hi >> (8 * i));
    }
    m->time_ns = (uint64_t)CAN(CAN_RX_TS_LO) | ((uint64_t)CAN(CAN_RX_TS_HI) << 32);
    CAN(CAN_RX_POP) = 1;
    return 1;
}

unsigned can_rx_level(void) { return CAN_STATUS_RX_LEVEL(CAN(CAN_STATUS)); }

void can_set_filter(unsigned n, uint32_t id, uint32_t mask, int extended)
{
    const uint32_t b = CAN_FILTER(n);
    CAN(b + CAN_FILTER_ID) = (extended ? CAN_ID_IDE : 0u) | id;
    CAN(b + CAN_FILTER_MASK) = CAN_ID_IDE | mask;
    CAN(b + CAN_FILTER_CTRL) = 1;
}

void can_disable_filter(unsigned n) { CAN(CAN_FILTER(n) + CAN_FILTER_CTRL) = 0; }
void can_enable_irq(uint32_t bits) { CAN(CAN_INT_ENABLE) = CAN(CAN_INT_ENABLE) | bits; }
uint32_t can_irq_status(void) { return CAN(CAN_INT_MASKED); }
void can_clear_irq(uint32_t bits) { CAN(CAN_INT_CLEAR) = bits; }
uint32_t can_tx_count(void) { return CAN(CAN_TX_COUNT); }
uint32_t can_rx_count(void) { return CAN(CAN_RX_COUNT); }
uint32_t can_rx_dropped(void) { return CAN(CAN_RX_DROPPED); }
